"""Policies that act on one point-cloud observation: the learned policy, and the paper's three baselines.

Every policy has ``legs`` and ``act(observation) -> Action``; observations are :class:`pcpolicy.Observation`
or a dict with its keys (unbatched, (N, 3) arrays in the robot base frame).
"""

from __future__ import annotations

import copy
import pathlib
import warnings
from typing import Any

import numpy as np
import torch

from . import __version__
from .config import HybridTD3Config, config_from_dict, config_to_dict
from .maps import (
    ActorMap,
    CriticMap,
    MapConstraint,
    apply_map_constraint,
    choose_locations,
    flow_motion_map,
    mask_scores,
    observation_indices,
    observation_to_tensors,
    prepare_inputs,
)
from .spaces import Action, Observation

CHECKPOINT_FORMAT = "pcpolicy.Policy"
CHECKPOINT_FORMAT_VERSION = 1


def as_observation(observation: Observation | dict[str, Any]) -> Observation:
    """Accept an Observation or its dict form; validates either way."""
    if isinstance(observation, Observation):
        return observation
    if isinstance(observation, dict):
        return Observation.from_dict(observation)
    raise TypeError(f"expected an Observation or an observation dict, got {type(observation).__name__}")


def greedy_action(scores: np.ndarray, motions: np.ndarray, legs: tuple[str, ...]) -> Action:
    """Returns the Action at the (point, leg) of highest score, with its motion.

    scores: (N_o, L) critic values, -inf where a constraint rules a pair out; motions: (N_o, L, 3) in [-1, 1];
    legs: the L leg names. Ties go to the first pair in (point, leg) order. Raises ValueError on mismatched shapes,
    a NaN score, or no finite score (nothing to act on).
    """
    scores, motions = np.asarray(scores), np.asarray(motions)
    if scores.ndim != 2 or scores.shape[1] != len(legs) or motions.shape != (*scores.shape, 3):
        raise ValueError(f"greedy_action needs scores (N_o, {len(legs)}) and motions (N_o, {len(legs)}, 3), got "
                         f"{scores.shape} and {motions.shape}")
    if np.isnan(scores).any():
        raise ValueError("greedy_action: the scores hold NaN")
    if not np.isfinite(scores).any():
        raise ValueError("greedy_action: no (point, leg) pair has a finite score")
    point, leg = np.unravel_index(int(np.argmax(scores)), scores.shape)
    return Action(leg=legs[int(leg)], point_index=int(point), motion=motions[point, leg])


def _batch(observation: Observation) -> dict[str, np.ndarray]:
    return {key: value[None] for key, value in observation.to_dict().items()}


class PointCloudPolicy:
    """Interface: ``legs`` and ``act(observation) -> Action``."""

    legs: tuple[str, ...]

    def act(self, observation: Observation | dict[str, Any]) -> Action:
        """Choose one primitive for the observation."""
        raise NotImplementedError


class Policy(PointCloudPolicy):
    """The learned policy: argmax over the critic map (points x legs) and the actor map's motion there.

    ``map_constraint`` (pcpolicy.maps.MapConstraint, default None): applied in ``maps()`` (and so ``act``,
    ``critic_map``), as HybridTD3 applies it in training; pairs it rules out score -inf. Not saved in checkpoints.
    """

    def __init__(
        self, config: HybridTD3Config, actor: ActorMap, critic: CriticMap, device: str | torch.device = "cpu",
        map_constraint: MapConstraint | None = None,
    ):
        self.map_constraint = map_constraint
        self.config = config
        self.legs = tuple(config.legs)
        self.device = torch.device(device)
        self.actor = actor.to(self.device).eval()
        self.critic = critic.to(self.device).eval()
        self._rng = np.random.default_rng(0)

    @classmethod
    def create(cls, config: HybridTD3Config, seed: int = 0) -> Policy:
        """Untrained networks for ``config`` (initialised from ``seed``)."""
        generator_state = torch.random.get_rng_state()
        torch.manual_seed(seed)
        try:
            actor = ActorMap(config.network, len(config.legs))
            critic = CriticMap(config.network, len(config.legs))
        finally:
            torch.random.set_rng_state(generator_state)
        return cls(config, actor, critic)

    @classmethod
    def from_networks(cls, config: HybridTD3Config, actor: ActorMap, critic: CriticMap) -> Policy:
        """Copy trained networks (e.g. HybridTD3's online actor and critic) into a CPU inference policy."""
        actor_copy = ActorMap(config.network, len(config.legs))
        critic_copy = CriticMap(config.network, len(config.legs), critic.n_critics)
        actor_copy.load_state_dict(copy.deepcopy(actor.state_dict()))
        critic_copy.load_state_dict(copy.deepcopy(critic.state_dict()))
        return cls(config, actor_copy, critic_copy)

    # -- inference ------------------------------------------------------------------------------------------

    @torch.no_grad()
    def maps(self, observation: Observation | dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        """Critic map Q1 (N_o, L) at the actor map, and the actor map (N_o, L, 3); one pass of each network.
        Under a map constraint: its motions, and -inf where it rules a pair out."""
        obs = as_observation(observation)
        tensors = observation_to_tensors(_batch(obs), self.device)
        indices = observation_indices(tensors, self.config.network)
        inputs = prepare_inputs(tensors, self.config.network.flow_scale)
        if self.config.motion_policy == "flow":  # trained as the flow baseline: motion is the goal flow
            motion = flow_motion_map(tensors["goal_flow"], len(self.legs), self.config.flow_motion_scale)
        else:
            motion = self.actor(inputs, indices)
        motion, allowed = apply_map_constraint(self.map_constraint, tensors, motion)
        q1 = self.critic.q_maps(self.critic.point_features(inputs, indices), motion, n_heads=1)[0]
        return mask_scores(q1, allowed)[0].cpu().numpy(), motion[0].cpu().numpy()

    def critic_map(self, observation: Observation | dict[str, Any]) -> np.ndarray:
        """Q (N_o, n_legs): the first critic's value of touching each object point with each leg (-inf where a
        map constraint rules the pair out)."""
        return self.maps(observation)[0]

    @torch.no_grad()
    def actor_map(self, observation: Observation | dict[str, Any]) -> np.ndarray:
        """Motion (N_o, n_legs, 3) in [-1, 1] per object point and leg; the actor alone (no critic pass)."""
        obs = as_observation(observation)
        tensors = observation_to_tensors(_batch(obs), self.device)
        if self.config.motion_policy == "flow":  # trained as the flow baseline: motion is the goal flow
            motion = flow_motion_map(tensors["goal_flow"], len(self.legs), self.config.flow_motion_scale)
        else:
            indices = observation_indices(tensors, self.config.network)
            motion = self.actor(prepare_inputs(tensors, self.config.network.flow_scale), indices)
        return motion[0].cpu().numpy()

    @torch.no_grad()
    def critic_map_at(self, observation: Observation | dict[str, Any], motion: np.ndarray) -> np.ndarray:
        """Q1 (N_o, L) at given per-point motions (N_o, L, 3) (used by the flow baseline)."""
        obs = as_observation(observation)
        tensors = observation_to_tensors(_batch(obs), self.device)
        indices = observation_indices(tensors, self.config.network)
        motion_t = torch.as_tensor(np.asarray(motion, dtype=np.float32)[None], device=self.device)
        q1 = self.critic.q_maps(self.critic.point_features(tensors, indices), motion_t, n_heads=1)[0]
        return q1[0].cpu().numpy()

    def act(self, observation: Observation | dict[str, Any]) -> Action:
        """Greedy action: the (point, leg) of highest Q and the actor map's motion there.

        A policy trained as a baseline acts as one: ``location_policy="random"`` picks a uniform (point, leg)
        (seeded rng), ``motion_policy="flow"`` uses the goal flow as motion.
        """
        q_map, motion_map = self.maps(observation)
        if self.config.location_policy == "random":
            if self.map_constraint is None:
                point, leg = int(self._rng.integers(q_map.shape[0])), int(self._rng.integers(q_map.shape[1]))
            else:  # uniform over the pairs the constraint allows
                point, leg = np.unravel_index(int(self._rng.choice(np.flatnonzero(np.isfinite(q_map)))),
                                              q_map.shape)
            return Action(leg=self.legs[leg], point_index=point, motion=motion_map[point, leg])
        choice = choose_locations(
            torch.as_tensor(q_map[None]), torch.as_tensor(motion_map[None]), beta=1.0, deterministic=True
        )
        return Action(
            leg=self.legs[int(choice.leg_index[0])],
            point_index=int(choice.point_index[0]),
            motion=choice.motion[0],
        )

    # -- checkpoints ----------------------------------------------------------------------------------------

    def save(self, path: str | pathlib.Path) -> pathlib.Path:
        """Write networks + config + package version to ``path`` (a .pt file)."""
        path = pathlib.Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        torch.save(
            {
                "format": CHECKPOINT_FORMAT,
                "format_version": CHECKPOINT_FORMAT_VERSION,
                "pcpolicy_version": __version__,
                "config": config_to_dict(self.config),
                "n_critics": self.critic.n_critics,
                "actor": self.actor.state_dict(),
                "critic": self.critic.state_dict(),
            },
            path,
        )
        return path

    @classmethod
    def from_checkpoint(cls, path: str | pathlib.Path, device: str | torch.device = "cpu") -> Policy:
        """Load a policy written by :meth:`save` (or HybridTD3.save_training_state's policy.pt)."""
        path = pathlib.Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"no policy checkpoint at {path}")
        data = torch.load(path, map_location=device, weights_only=True)
        if not isinstance(data, dict) or data.get("format") != CHECKPOINT_FORMAT:
            raise ValueError(f"{path} is not a pcpolicy Policy checkpoint")
        if data.get("format_version") != CHECKPOINT_FORMAT_VERSION:
            raise ValueError(
                f"{path} has checkpoint format {data.get('format_version')}, "
                f"this pcpolicy reads {CHECKPOINT_FORMAT_VERSION}"
            )
        saved_version = str(data.get("pcpolicy_version"))
        if saved_version.split(".")[0] != __version__.split(".")[0]:
            warnings.warn(
                f"{path} was written by pcpolicy {saved_version}, this is {__version__}", stacklevel=2
            )
        config = config_from_dict(data["config"])
        actor = ActorMap(config.network, len(config.legs))
        critic = CriticMap(config.network, len(config.legs), int(data["n_critics"]))
        actor.load_state_dict(data["actor"])
        critic.load_state_dict(data["critic"])
        policy = cls(config, actor, critic, device=device)
        policy.checkpoint_version = saved_version
        return policy


#: Checkpoints shipped as package data: name -> what produced them.
SHIPPED_CHECKPOINTS = {
    "pushbox_selftest_cpu": "python -m pcpolicy selftest --seed 0 (PushBoxEnv selftest task, 64+64 points, "
    "CPU network, one leg FL, 3000 env steps)",
}


def shipped_checkpoint(name: str = "pushbox_selftest_cpu") -> pathlib.Path:
    """Path of a checkpoint shipped with the package (see SHIPPED_CHECKPOINTS); load with Policy.from_checkpoint."""
    if name not in SHIPPED_CHECKPOINTS:
        raise ValueError(f"unknown shipped checkpoint {name!r}; available: {sorted(SHIPPED_CHECKPOINTS)}")
    return pathlib.Path(__file__).resolve().parent / "checkpoints" / f"{name}.pt"


class RandomLocationPolicy(PointCloudPolicy):
    """Baseline: uniformly random object point (and leg); motion from a learned actor map at that point."""

    def __init__(self, policy: Policy, seed: int | np.random.Generator = 0):
        self.policy = policy
        self.legs = policy.legs
        self.rng = np.random.default_rng(seed)

    def act(self, observation: Observation | dict[str, Any]) -> Action:
        """Uniform (point, leg); the actor's motion for it."""
        obs = as_observation(observation)
        point = int(self.rng.integers(obs.n_object))
        leg = int(self.rng.integers(len(self.legs)))
        motion = self.policy.actor_map(obs)[point, leg]
        return Action(leg=self.legs[leg], point_index=point, motion=motion)


class FlowPolicy(PointCloudPolicy):
    """Baseline: learned location (critic map), motion = the goal flow at that point / ``motion_scale``.

    ``motion_scale`` is the executor's metres per unit motion; the flow is clipped into [-1, 1].
    """

    def __init__(self, policy: Policy, motion_scale: float):
        if motion_scale <= 0:
            raise ValueError(f"motion_scale must be > 0, got {motion_scale}")
        self.policy = policy
        self.legs = policy.legs
        self.motion_scale = float(motion_scale)

    def flow_motions(self, observation: Observation) -> np.ndarray:
        """Per point and leg motion (N_o, L, 3) from the goal flow."""
        motion = np.clip(observation.goal_flow / self.motion_scale, -1.0, 1.0)
        return np.repeat(motion[:, None, :], len(self.legs), axis=1).astype(np.float32)

    def act(self, observation: Observation | dict[str, Any]) -> Action:
        """Argmax of the critic map at flow motions."""
        obs = as_observation(observation)
        motions = self.flow_motions(obs)
        return greedy_action(self.policy.critic_map_at(obs, motions), motions, self.legs)


def goal_tilt_deg_batch(object_points: torch.Tensor, goal_flow: torch.Tensor) -> torch.Tensor:
    """Returns (B,) the tilt (deg) each goal still asks for: the angle by which the rotation that best carries a
    cloud's points onto points + flow (Kabsch, least squares) moves the vertical. ~90 before a 90° flip, ~0 once
    the goal face is up, whatever turn about the vertical is left. Batched and on the tensors' device, for map
    constraints; no input checks (goal_tilt_deg checks one cloud).

    Args:
      object_points: (B, N >= 3, 3) object points, z up (m).
      goal_flow: (B, N, 3) their goal flow, same frame (m).
    """
    points = object_points.double()
    a = points - points.mean(dim=1, keepdim=True)
    target = points + goal_flow.double()
    b = target - target.mean(dim=1, keepdim=True)
    u, _, vh = torch.linalg.svd(a.transpose(1, 2) @ b)
    v = vh.transpose(1, 2)
    reflection = torch.where(torch.linalg.det(v @ u.transpose(1, 2)) < 0.0, -1.0, 1.0).to(points.dtype)
    # R = V diag(1, 1, d) U^T; only R_zz is needed: sum_k V_zk d_k U_zk
    signs = torch.stack([torch.ones_like(reflection), torch.ones_like(reflection), reflection], dim=1)
    r_zz = (v[:, 2, :] * signs * u[:, 2, :]).sum(dim=1)
    return torch.rad2deg(torch.arccos(r_zz.clamp(-1.0, 1.0))).to(object_points.dtype)


def goal_tilt_deg(object_points: np.ndarray, goal_flow: np.ndarray) -> float:
    """Returns the tilt (deg) the goal still asks for, as goal_tilt_deg_batch does, for one cloud.

    Args:
      object_points: (N >= 3, 3) object points, z up (m).
      goal_flow: (N, 3) their goal flow, same frame (m).
    """
    points, flow = np.asarray(object_points, dtype=np.float64), np.asarray(goal_flow, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3 or flow.shape != points.shape or len(points) < 3:
        raise ValueError(f"need (N >= 3, 3) points and flow of the same shape, got {points.shape} and {flow.shape}")
    if not (np.all(np.isfinite(points)) and np.all(np.isfinite(flow))):
        raise ValueError("goal_tilt_deg got non-finite points or flow")
    return float(goal_tilt_deg_batch(torch.from_numpy(points[None]), torch.from_numpy(flow[None]))[0])


class PlanningPolicy(PointCloudPolicy):
    """Scripted baseline as the paper describes it.

    Push (the goal keeps the object upright): contact = centre of the object side facing away from the goal
    direction, motion = the goal direction (horizontal) with magnitude set by the remaining distance, plus a
    fixed downward component. Flip (the goal tilts the object's up axis by more than ``flip_tilt_deg``):
    contact = midpoint of the top edge on the side opposite the flip direction, motion along the flip
    direction. The leg is the one on the contact's side (y > 0: first leg, else the last leg).

    ``contact_height`` (m, default None: the paper's side centre) instead puts the push contact that far above
    the cloud's lowest point, on the side facing away from the goal and nearest the line through the cloud's
    centre along the goal direction: a low push slides an object that a push at mid-side would tip over (a box
    standing on its side on a high-friction floor slides only while the contact is below about half its base).
    ``flip_lift`` (default 0, the paper's horizontal flip) gives the flip motion that upward component, the
    horizontal part scaled to keep it a unit vector: the foot then drags the trailing top edge up as it pushes, which
    tips a wide, flat box that a horizontal push only slides.
    """

    def __init__(
        self,
        legs: tuple[str, ...] = ("FL",),
        *,
        motion_scale: float = 0.12,
        push_gain: float = 1.0,
        push_down: float = 0.2,
        flip_tilt_deg: float = 45.0,
        side_band: float = 0.15,
        contact_height: float | None = None,
        flip_lift: float = 0.0,
    ):
        if motion_scale <= 0:
            raise ValueError(f"motion_scale must be > 0, got {motion_scale}")
        if contact_height is not None and not (np.isfinite(contact_height) and contact_height >= 0.0):
            raise ValueError(f"contact_height must be None or a finite height >= 0 (m), got {contact_height}")
        self.legs = tuple(legs)
        self.motion_scale = float(motion_scale)
        self.push_gain = float(push_gain)
        self.push_down = float(push_down)
        self.flip_tilt_deg = float(flip_tilt_deg)
        self.side_band = float(side_band)
        self.contact_height = None if contact_height is None else float(contact_height)
        if not (np.isfinite(flip_lift) and 0.0 <= flip_lift < 1.0):
            raise ValueError(f"flip_lift must be in [0, 1), got {flip_lift}")
        self.flip_lift = float(flip_lift)

    def _leg_for(self, point: np.ndarray) -> str:
        return self.legs[0] if point[1] >= 0.0 or len(self.legs) == 1 else self.legs[-1]

    def _band_centre(self, points: np.ndarray, direction: np.ndarray, low_side: bool) -> int:
        """Index of the point nearest the centre of the band of points extreme along ``direction``."""
        projection = points @ direction
        extent = projection.max() - projection.min()
        width = max(self.side_band * extent, 1e-3)
        in_band = (
            projection <= projection.min() + width if low_side else projection >= projection.max() - width
        )
        band = points[in_band]
        centre = band.mean(axis=0)
        candidates = np.flatnonzero(in_band)
        return int(candidates[np.argmin(np.linalg.norm(band - centre, axis=1))])

    def _low_back_point(self, points: np.ndarray, direction: np.ndarray) -> int:
        """Index of the point at ``contact_height`` above the lowest point (within 8 mm; all points if fewer
        than 3 are), extreme against ``direction`` (within 1 cm) and nearest the centre line along it."""
        centred = points - points.mean(axis=0)
        rows = np.flatnonzero(np.abs(points[:, 2] - points[:, 2].min() - self.contact_height) < 0.008)
        if len(rows) < 3:
            rows = np.arange(len(points))
        along = centred[rows] @ direction
        back = rows[along <= along.min() + 0.01]
        side = np.array([-direction[1], direction[0], 0.0])
        return int(back[np.argmin(np.abs(centred[back] @ side))])

    def is_flip(self, observation: Observation) -> bool:
        """Whether the goal tilts the object's vertical axis by more than ``flip_tilt_deg``."""
        tilt = goal_tilt_deg(observation.object_points, observation.goal_flow)
        return bool(tilt > self.flip_tilt_deg)

    def act(self, observation: Observation | dict[str, Any]) -> Action:
        """Scripted contact and motion."""
        obs = as_observation(observation)
        points = obs.object_points.astype(np.float64)
        flow = obs.goal_flow.astype(np.float64)
        if self.is_flip(obs):
            top = points[:, 2] >= points[:, 2].max() - self.side_band * np.ptp(points[:, 2])
            # The flip direction is where the top goes relative to the whole object: the goal's translation
            # (10-20 cm forward) would otherwise swamp the few centimetres of the rotation.
            direction = flow[top].mean(axis=0) - flow.mean(axis=0)
            direction[2] = 0.0
            direction = direction / max(np.linalg.norm(direction), 1e-9)
            top_indices = np.flatnonzero(top)
            index = int(top_indices[self._band_centre(points[top_indices], direction, low_side=True)])
            horizontal = np.sqrt(1.0 - self.flip_lift**2)
            motion = np.array([horizontal * direction[0], horizontal * direction[1], self.flip_lift])
        else:
            mean_flow = flow.mean(axis=0)
            horizontal = np.array([mean_flow[0], mean_flow[1], 0.0])
            distance = np.linalg.norm(horizontal)
            direction = horizontal / max(distance, 1e-9)
            index = (self._band_centre(points, direction, low_side=True) if self.contact_height is None
                     else self._low_back_point(points, direction))
            magnitude = min(1.0, self.push_gain * distance / self.motion_scale)
            motion = direction * magnitude
            motion[2] = -self.push_down
        motion = np.clip(motion, -1.0, 1.0)
        return Action(leg=self._leg_for(points[index]), point_index=int(index), motion=motion)
