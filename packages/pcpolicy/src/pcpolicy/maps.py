"""Actor map and twin critic maps on PointNet++ per-point features, and the location policy over them.

Shapes: B observations, N_o object points, N = N_o + N_b points, L legs. The networks see every point (object
and background, normalised together) with per-point features [object mask, goal flow * flow_scale] (flow is
zero on background points, as HACMan) and return outputs for object points only:

* actor map:  motion (B, N_o, L, 3) in [-1, 1] (tanh), one motion per point per leg;
* critic map: Q (B, N_o, L) for each of the twin critics, at a given motion per point per leg.

One forward pass of each network scores every object point for every leg.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import torch
from torch import nn

from .config import NetworkConfig
from .pointnet2 import PointNet2Segmentation, compute_sampling_indices, normalise_points
from .spaces import BACKGROUND_POINTS, GOAL_FLOW, OBJECT_POINTS

#: Per-point input features: object mask (1) + goal flow (3).
IN_FEATURES = 4


class PreparedInputs(NamedTuple):
    """Network inputs of a batch: normalised points (B, N, 3) and per-point features (B, N, 4)."""

    points: torch.Tensor
    features: torch.Tensor


def as_inputs(observation: dict[str, torch.Tensor] | PreparedInputs, flow_scale: float) -> PreparedInputs:
    """Prepared inputs as they are, or prepared from an observation dict (share them across networks)."""
    if isinstance(observation, PreparedInputs):
        return observation
    return prepare_inputs(observation, flow_scale)


def prepare_inputs(observation: dict[str, torch.Tensor], flow_scale: float) -> PreparedInputs:
    """Batched observation dict -> normalised points (B, N, 3) and features (B, N, 4); object points first."""
    obj = observation[OBJECT_POINTS]
    background = observation[BACKGROUND_POINTS]
    flow = observation[GOAL_FLOW]
    batch, n_object, _ = obj.shape
    n_background = background.shape[1]
    points = normalise_points(torch.cat([obj, background], dim=1))
    mask = torch.cat([obj.new_ones(batch, n_object, 1), obj.new_zeros(batch, n_background, 1)], dim=1)
    flow_features = torch.cat([flow * flow_scale, flow.new_zeros(batch, n_background, 3)], dim=1)
    return PreparedInputs(points, torch.cat([mask, flow_features], dim=-1))


def observation_indices(
    observation: dict[str, torch.Tensor], network: NetworkConfig
) -> dict[str, torch.Tensor]:
    """Sampling/grouping indices of a batched observation (compute once, reuse in every pass)."""
    points, _ = prepare_inputs(observation, network.flow_scale)
    return compute_sampling_indices(points, network.backbone, observation[OBJECT_POINTS].shape[1])


def mlp(in_features: int, hidden: tuple[int, ...], out_features: int) -> nn.Sequential:
    """Linear+ReLU hidden layers and a linear output."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(in_features, width), nn.ReLU()]
        in_features = width
    layers.append(nn.Linear(in_features, out_features))
    return nn.Sequential(*layers)


class ActorMap(nn.Module):
    """Per object point and leg, a motion vector in [-1, 1]^3."""

    def __init__(self, network: NetworkConfig, n_legs: int):
        super().__init__()
        self.network = network
        self.n_legs = n_legs
        self.backbone = PointNet2Segmentation(network.backbone, IN_FEATURES)
        self.head = mlp(self.backbone.out_features, network.head_mlp, 3 * n_legs)
        # Start with small motions: the critic first learns around zero motion, where its gradient is informative
        # (away from a face the push does nothing and Q is flat in the motion).
        with torch.no_grad():
            self.head[-1].weight.mul_(0.1)
            self.head[-1].bias.zero_()

    def forward(self, observation: dict[str, torch.Tensor], indices: dict[str, torch.Tensor]) -> torch.Tensor:
        """Motion map (B, N_o, L, 3)."""
        points, features = as_inputs(observation, self.network.flow_scale)
        per_point = self.backbone(points, features, indices)
        out = torch.tanh(self.head(per_point))
        return out.reshape(*out.shape[:2], self.n_legs, 3)


class CriticHead(nn.Module):
    """MLP on [point feature, motion] -> one Q per leg; first layer split so point features project once."""

    def __init__(self, in_features: int, hidden: tuple[int, ...], n_legs: int):
        super().__init__()
        width = hidden[0] if hidden else n_legs
        self.feature_projection = nn.Linear(in_features, width)
        self.motion_projection = nn.Linear(3, width, bias=False)
        self.rest = nn.Sequential(nn.ReLU(), *mlp(width, hidden[1:], n_legs)) if hidden else nn.Identity()

    def forward(self, point_features: torch.Tensor, motion: torch.Tensor) -> torch.Tensor:
        """point_features (..., F) and motion (..., 3) with equal leading shape -> (..., L)."""
        return self.rest(self.feature_projection(point_features) + self.motion_projection(motion))

    def per_leg(self, point_features: torch.Tensor, motion: torch.Tensor) -> torch.Tensor:
        """point_features (B, T, F), motion (B, T, L, 3) -> Q (B, T, L) of leg l at motion[..., l, :]."""
        hidden = self.feature_projection(point_features).unsqueeze(2) + self.motion_projection(motion)
        return self.rest(hidden).diagonal(dim1=-2, dim2=-1)


class CriticMap(nn.Module):
    """Twin critics sharing one PointNet++ backbone (as SB3's ContinuousCritic shares its extractor).

    Each head maps [point feature, motion] to one Q per leg; Q of leg l is read at leg l's motion.
    """

    def __init__(self, network: NetworkConfig, n_legs: int, n_critics: int = 2):
        super().__init__()
        self.network = network
        self.n_legs = n_legs
        self.n_critics = n_critics
        self.backbone = PointNet2Segmentation(network.backbone, IN_FEATURES)
        self.heads = nn.ModuleList(
            [CriticHead(self.backbone.out_features, network.head_mlp, n_legs) for _ in range(n_critics)]
        )

    def point_features(
        self,
        observation: dict[str, torch.Tensor],
        indices: dict[str, torch.Tensor],
        targets: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """Per-point critic features (B, T, F) of the target object points (default all N_o)."""
        points, features = as_inputs(observation, self.network.flow_scale)
        return self.backbone(points, features, indices, targets)

    def q_maps(
        self, point_features: torch.Tensor, motion: torch.Tensor, n_heads: int | None = None
    ) -> list[torch.Tensor]:
        """point_features (B, T, F), motion (B, T, L, 3) -> per head Q (B, T, L), leg l at motion[..., l, :]."""
        heads = self.heads if n_heads is None else self.heads[:n_heads]
        return [head.per_leg(point_features, motion) for head in heads]

    def q_at(
        self, point_features: torch.Tensor, motion: torch.Tensor, leg: torch.Tensor
    ) -> list[torch.Tensor]:
        """point_features (B, F) of the chosen point, motion (B, 3), leg (B,) long -> per head Q (B,)."""
        return [head(point_features, motion).gather(1, leg.unsqueeze(1)).squeeze(1) for head in self.heads]

    def forward(
        self, observation: dict[str, torch.Tensor], indices: dict[str, torch.Tensor], motion: torch.Tensor
    ) -> list[torch.Tensor]:
        """Critic maps: per head Q (B, N_o, L) at the motion map (B, N_o, L, 3)."""
        return self.q_maps(self.point_features(observation, indices), motion)


def _leg_rows(module: ActorMap | CriticMap) -> dict[str, int]:
    """Returns each state-dict entry of `module` whose leading dimension is per leg, with the rows each leg owns."""
    if isinstance(module, ActorMap):
        last = f"head.{len(module.head) - 1}"
        return {f"{last}.weight": 3, f"{last}.bias": 3}  # motion rows are (leg, xyz), leg-major
    rows: dict[str, int] = {}
    for i, head in enumerate(module.heads):
        if isinstance(head.rest, nn.Identity):  # no hidden layer: the projections themselves output one Q per leg
            names = ("feature_projection.weight", "feature_projection.bias", "motion_projection.weight")
        else:
            last = f"rest.{len(head.rest) - 1}"
            names = (f"{last}.weight", f"{last}.bias")
        rows.update({f"heads.{i}.{name}": 1 for name in names})
    return rows


def leg_subset_state(module: ActorMap | CriticMap, leg_indices: list[int]) -> dict[str, torch.Tensor]:
    """Returns a copy of `module`'s state dict for a map over the legs `leg_indices` (of module's legs, in order).

    The backbone and hidden layers are shared by all legs and copied whole; the output rows of each kept leg are
    copied, the others dropped. Raises ValueError on a leg index out of range.
    """
    if not leg_indices or any(not 0 <= i < module.n_legs for i in leg_indices):
        raise ValueError(f"leg indices {leg_indices} are not a non-empty subset of range({module.n_legs})")
    state = {name: tensor.detach().clone() for name, tensor in module.state_dict().items()}
    for name, per_leg in _leg_rows(module).items():
        rows = torch.tensor([leg * per_leg + k for leg in leg_indices for k in range(per_leg)])
        state[name] = state[name].index_select(0, rows).clone()
    return state


def flow_motion_map(goal_flow: torch.Tensor, n_legs: int, motion_scale: float) -> torch.Tensor:
    """Flow baseline's motions: goal flow (B, N_o, 3) / ``motion_scale`` clipped to [-1, 1], per leg (B, N_o, L, 3)."""
    motion = (goal_flow / motion_scale).clamp(-1.0, 1.0)
    return motion.unsqueeze(2).expand(-1, -1, n_legs, -1)


@dataclass(frozen=True)
class LocationChoice:
    """Chosen location per observation: point (B,), leg (B,), motion (B, 3), and the scores it came from."""

    point_index: np.ndarray
    leg_index: np.ndarray
    motion: np.ndarray
    q_map: np.ndarray  # (B, N_o, L) Q1 at the actor's motions
    motion_map: np.ndarray  # (B, N_o, L, 3)


def location_probabilities(q_map: torch.Tensor, beta: float) -> torch.Tensor:
    """softmax(Q / β) over object points and legs jointly: (B, N_o, L) -> (B, N_o * L); -inf scores get 0."""
    return torch.softmax(q_map.reshape(q_map.shape[0], -1) / beta, dim=1)


def location_expectation(q_map: torch.Tensor, beta: float, *, allowed: torch.Tensor | None = None,
                         uniform: bool = False) -> torch.Tensor:
    """Returns (B,) the expectation of Q (B, N_o, L) under the location policy: softmax(Q/β) over points and legs
    (weights not differentiated), or uniform (the random-location baseline); over the ``allowed`` pairs (B, N_o, L)
    bool only when given. The TD target and the actor loss both take it."""
    flat_q = q_map.reshape(q_map.shape[0], -1)
    if uniform:
        weights = torch.ones_like(flat_q) if allowed is None else allowed.reshape(flat_q.shape).to(flat_q.dtype)
        weights = weights / weights.sum(dim=1, keepdim=True)
    else:
        weights = location_probabilities(mask_scores(q_map.detach(), allowed), beta)
    if allowed is not None:  # 0 weight times -inf would be nan
        flat_q = flat_q.masked_fill(~allowed.reshape(flat_q.shape), 0.0)
    return (weights * flat_q).sum(dim=1)


#: A map constraint: ``constraint(observations, motion) -> (motion, allowed)``. ``observations`` holds the raw
#: batched tensors (object_points, background_points, goal_flow: (B, N, 3), robot base frame, m), ``motion`` the
#: actor map (B, N_o, L, 3) in [-1, 1]. It returns the motions to score and act with (same shape, in [-1, 1],
#: differentiable in ``motion`` so that the actor trains through it) and which (point, leg) pairs may be chosen,
#: (B, N_o, L) bool with at least one per observation. HybridTD3 and Policy apply it wherever a map is scored:
#: acting, exploring, the TD target and the actor loss, so the critic learns the values of what is executed.
MapConstraint = Callable[[dict[str, torch.Tensor], torch.Tensor], tuple[torch.Tensor, torch.Tensor]]


def apply_map_constraint(
    constraint: MapConstraint | None, observations: dict[str, torch.Tensor], motion: torch.Tensor
) -> tuple[torch.Tensor, torch.Tensor | None]:
    """Returns the constrained motion map (B, N_o, L, 3) and allowed pairs (B, N_o, L) bool, or the motion map
    unchanged and None without a constraint; a constraint whose output is malformed raises, naming the problem."""
    if constraint is None:
        return motion, None
    constrained, allowed = constraint(observations, motion)
    if not isinstance(constrained, torch.Tensor) or constrained.shape != motion.shape:
        raise ValueError(f"map constraint must return a motion map of shape {tuple(motion.shape)}, got "
                         f"{getattr(constrained, 'shape', type(constrained).__name__)}")
    if not isinstance(allowed, torch.Tensor) or allowed.dtype != torch.bool or allowed.shape != motion.shape[:-1]:
        raise ValueError(f"map constraint must return a bool mask of shape {tuple(motion.shape[:-1])}, got "
                         f"{getattr(allowed, 'dtype', type(allowed).__name__)} {getattr(allowed, 'shape', '')}")
    if not bool(torch.isfinite(constrained).all()) or float(constrained.detach().abs().max()) > 1.0 + 1e-6:
        raise ValueError("map constraint returned motions that are not finite or leave [-1, 1]")
    if not bool(allowed.reshape(allowed.shape[0], -1).any(dim=1).all()):
        raise ValueError("map constraint allowed no (point, leg) pair for some observation")
    return constrained, allowed


class ChainedMapConstraint:
    """Map constraint that applies several in turn: each gets the motions the one before returned, and narrows the
    allowed pairs; where one would leave an observation no pair, that observation keeps the pairs allowed before
    it (each constraint's own output is still checked as apply_map_constraint checks it).

    constraints: the map constraints (pcpolicy.maps.MapConstraint), applied first to last. ``narrowing_skipped``
    counts, per constraint, the observations whose narrowing was skipped that way.
    """

    def __init__(self, *constraints: MapConstraint):
        if not constraints:
            raise ValueError("a chained map constraint needs at least one constraint")
        for constraint in constraints:
            if not callable(constraint):
                raise TypeError(f"a map constraint must be callable, got {type(constraint).__name__}")
        self.constraints = tuple(constraints)
        self.narrowing_skipped = [0] * len(constraints)

    def __call__(self, observations: dict[str, torch.Tensor], motion: torch.Tensor):
        """Returns the last constraint's motions (B, N_o, L, 3) and the narrowed allowed pairs (B, N_o, L) bool."""
        allowed = None
        for index, constraint in enumerate(self.constraints):
            motion, own = apply_map_constraint(constraint, observations, motion)
            narrowed = own if allowed is None else allowed & own
            empty = ~narrowed.reshape(narrowed.shape[0], -1).any(dim=1)  # (B,)
            self.narrowing_skipped[index] += int(empty.sum())
            allowed = torch.where(empty[:, None, None], allowed, narrowed) if allowed is not None else narrowed
        return motion, allowed


def chain_map_constraints(*constraints: MapConstraint | None) -> MapConstraint | None:
    """Returns one map constraint applying ``constraints`` (None entries left out) first to last, as
    ChainedMapConstraint does; the constraint itself where only one is given, None where none is."""
    given = [constraint for constraint in constraints if constraint is not None]
    if not given:
        return None
    return given[0] if len(given) == 1 else ChainedMapConstraint(*given)


def mask_scores(q_map: torch.Tensor, allowed: torch.Tensor | None) -> torch.Tensor:
    """Q (B, N_o, L) with the pairs a constraint rules out at -inf (never chosen, weight 0 in softmax)."""
    return q_map if allowed is None else q_map.masked_fill(~allowed, float("-inf"))


def choose_locations(
    q_map: torch.Tensor,
    motion_map: torch.Tensor,
    *,
    beta: float,
    deterministic: bool,
    epsilon: float = 0.0,
    motion_noise: float = 0.0,
    rng: np.random.Generator | None = None,
    allowed: torch.Tensor | None = None,
) -> LocationChoice:
    """Location policy, batched over observations.

    Deterministic: argmax of Q over points and legs. Otherwise sample from softmax(Q/β); with probability
    ``epsilon`` a uniformly random (point, leg) instead, among the ``allowed`` pairs (B, N_o, L) bool when given
    (Q is then -inf elsewhere, see mask_scores); Gaussian ``motion_noise`` is added to the motion.
    """
    batch, n_object, n_legs = q_map.shape
    flat_q = q_map.reshape(batch, -1)
    if deterministic:
        choice = flat_q.argmax(dim=1).cpu().numpy()
    else:
        if rng is None:
            raise ValueError("a stochastic location choice needs an rng")
        probabilities = location_probabilities(q_map, beta).double().cpu().numpy()
        cumulative = np.cumsum(probabilities, axis=1)
        draws = rng.random(batch) * cumulative[:, -1]
        choice = np.minimum((cumulative < draws[:, None]).sum(axis=1), n_object * n_legs - 1)
        explore = rng.random(batch) < epsilon
        if allowed is None:
            choice = np.where(explore, rng.integers(0, n_object * n_legs, size=batch), choice)
        else:
            allowed_flat = allowed.reshape(batch, -1).cpu().numpy()
            for i in np.flatnonzero(explore):
                choice[i] = rng.choice(np.flatnonzero(allowed_flat[i]))
    point_index, leg_index = np.divmod(choice, n_legs)
    motion_np = motion_map.detach().cpu().numpy()
    motion = motion_np[np.arange(batch), point_index, leg_index].astype(np.float32)
    if motion_noise > 0.0:
        if rng is None:
            raise ValueError("motion noise needs an rng")
        motion = np.clip(motion + rng.normal(0.0, motion_noise, size=motion.shape), -1.0, 1.0).astype(
            np.float32
        )
    return LocationChoice(
        point_index=point_index.astype(np.int64),
        leg_index=leg_index.astype(np.int64),
        motion=motion,
        q_map=q_map.detach().cpu().numpy(),
        motion_map=motion_np,
    )


def observation_to_tensors(
    observation: dict[str, np.ndarray], device: torch.device | str = "cpu"
) -> dict[str, torch.Tensor]:
    """Batched numpy observation dict -> float32 tensors on ``device``."""
    return {
        key: torch.as_tensor(np.asarray(observation[key]), dtype=torch.float32, device=device)
        for key in (OBJECT_POINTS, BACKGROUND_POINTS, GOAL_FLOW)
    }
