"""A reach test on the observation alone: the legs' workspace after the COM shift, tabulated at one stand.

The critic-map policy weighs every (object point, leg) pair by softmax(Q/β) in its TD target and its actor loss,
but the controller acts only on pairs its leg can reach (evaluation walks the ranking to the first reachable one).
About a fifth of the bundled multi policy's softmax mass lies on pairs it cannot reach (session 30's probe), and
fine-tunes raise it. The true test (`legctl.reachable_contacts`) needs the robot's state, which a replay buffer
does not hold; but the robot stands nearly the same way at every decision (joint angles within 0.04 rad of the
first stand on multi-push-fixed, 0.10 rad on box-flip-push; session 31), so reach is nearly a function of the
contact and push in the base frame.

`ReachGrid` tabulates, at one nominal stand, which base-frame points each leg reaches from its COM-shifted pose at
each crouch level (`legctl.reachable_points_by_crouch`). `ReachMapConstraint` is a pcpolicy map constraint
(pcpolicy.maps.MapConstraint) that allows a pair when, at some crouch level, the grid reaches both the foot
centre's target (the contact moved back by the standoff) and its pre-contact point, as the controller's test
asks. Given to `HybridTD3.map_constraint` (`legmanip train --reach-mask`) the rollout, the TD target and the actor
loss weigh reachable pairs only; the rollout and evaluation still check the true test. A policy trained so has
never learned the values of the pairs the mask rules out, so it acts under the same mask (`ReachMasked`, `legmanip
eval --reach-mask RUN/reach_grid.npz`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

import legctl
from legmanip.map_constraints import ConstrainedPolicy
from pcpolicy.spaces import OBJECT_POINTS

#: The grid's default extent (base frame, m): from the ground (about 28 cm below the base) to above the tallest
#: object's pre-contact points, and beyond a front foot's reach ahead and aside; points outside count as
#: unreachable. At 1 cm a grid of one crouch level takes about 45-50 s to build (2 legs; session 31). It agrees with
#: the true test on 98.6 % of the pairs of 18 multi-push-fixed observations and 99.3 % of 30 box-flip-push ones
#: (three crouch levels; results/2026-12-24-s31/reachmap).
DEFAULT_LOW_M = (0.0, -0.35, -0.34)
DEFAULT_HIGH_M = (0.65, 0.35, 0.04)
DEFAULT_RESOLUTION_M = 0.01


@dataclass(frozen=True, eq=False)
class ReachGrid:
    """Which base-frame points each leg reaches after the COM shift, per crouch level, on a regular grid.

    legs: the leg names, in the policy's leg order; origin_m: (3,) the centre of cell (0, 0, 0), base frame, m;
    resolution_m: the cell size, m; reached: (L, C, nx, ny, nz) bool, per leg and crouch level of
    `legctl.crouch_levels`.
    """

    legs: tuple[str, ...]
    origin_m: np.ndarray
    resolution_m: float
    reached: np.ndarray

    def __post_init__(self):
        if self.reached.ndim != 5 or self.reached.shape[0] != len(self.legs) or self.reached.dtype != bool:
            raise ValueError(f"reached must be bool (L={len(self.legs)}, C, nx, ny, nz), got "
                             f"{self.reached.dtype} {self.reached.shape}")
        if np.shape(self.origin_m) != (3,) or not (np.isfinite(self.resolution_m) and self.resolution_m > 0):
            raise ValueError(f"origin_m must be (3,) and resolution_m positive, got {self.origin_m}, "
                             f"{self.resolution_m}")

    @classmethod
    def build(cls, model: legctl.RobotModel, controller_config: legctl.ControllerConfig, state: legctl.RobotState,
              legs: tuple[str, ...], *, low_m=DEFAULT_LOW_M, high_m=DEFAULT_HIGH_M,
              resolution_m: float = DEFAULT_RESOLUTION_M) -> ReachGrid:
        """Tabulates the reach of `legs` from the four-leg stand `state` with the controller's settings, on cells
        of `resolution_m` (m) spanning `low_m`..`high_m` (3,) (base frame of `state`, m)."""
        low, high = np.asarray(low_m, dtype=np.float64), np.asarray(high_m, dtype=np.float64)
        if low.shape != (3,) or high.shape != (3,) or not np.all(high > low):
            raise ValueError(f"low_m and high_m must be (3,) with high > low, got {low_m}, {high_m}")
        if not (np.isfinite(resolution_m) and resolution_m > 0):
            raise ValueError(f"resolution_m must be positive, got {resolution_m}")
        counts = np.floor((high - low) / resolution_m + 1e-9).astype(int) + 1  # high itself a centre, if on one
        axes = [low[i] + resolution_m * np.arange(counts[i]) for i in range(3)]
        centres = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        levels = len(legctl.crouch_levels(controller_config))
        reached = np.stack([legctl.reachable_points_by_crouch(model, controller_config, state, leg, centres)
                            .reshape(levels, *counts) for leg in legs])
        return cls(legs=tuple(legs), origin_m=low, resolution_m=float(resolution_m), reached=reached)

    def save(self, path) -> None:
        """Writes the grid to `path` (.npz)."""
        np.savez_compressed(path, legs=np.array(self.legs), origin_m=self.origin_m,
                            resolution_m=np.array(self.resolution_m), reached=self.reached)

    @classmethod
    def load(cls, path) -> ReachGrid:
        """Reads a grid that `save` wrote; a file that is not one raises ValueError naming it."""
        with np.load(path) as data:
            missing = {"legs", "origin_m", "resolution_m", "reached"} - set(data.files)
            if missing:
                raise ValueError(f"{path} is not a reach grid: it lacks {sorted(missing)}")
            return cls(legs=tuple(str(leg) for leg in data["legs"]), origin_m=data["origin_m"].astype(np.float64),
                       resolution_m=float(data["resolution_m"]), reached=data["reached"].astype(bool))

    def settings(self) -> dict:
        """Returns what defines the grid besides the robot (as train_config.json records it)."""
        high = self.origin_m + self.resolution_m * (np.array(self.reached.shape[2:]) - 1)
        return {"legs": list(self.legs), "low_m": np.round(self.origin_m, 6).tolist(),
                "high_m": np.round(high, 6).tolist(), "resolution_m": self.resolution_m,
                "crouch_levels": int(self.reached.shape[1])}

    def reaches(self, points: torch.Tensor) -> torch.Tensor:
        """Returns (..., L, C) bool: whether leg l (the points' second-last axis) reaches each point at each crouch
        level, from the nearest cell; outside the grid False.

        points: (..., L, 3) base frame, m, one point per leg.
        """
        if points.shape[-2:] != (len(self.legs), 3):
            raise ValueError(f"points must be (..., {len(self.legs)}, 3), got {tuple(points.shape)}")
        if not bool(torch.isfinite(points).all()):
            raise ValueError("points must be finite")
        table = torch.as_tensor(self.reached)
        shape = torch.tensor(self.reached.shape[2:])
        cells = torch.round((points.detach().double() - torch.as_tensor(self.origin_m)) / self.resolution_m).long()
        inside = ((cells >= 0) & (cells < shape)).all(dim=-1)  # (..., L)
        cells = torch.minimum(cells.clamp_min(0), shape - 1)
        leg = torch.arange(len(self.legs)).expand(cells.shape[:-1])
        found = table[leg, :, cells[..., 0], cells[..., 1], cells[..., 2]]  # (..., L, C)
        return found & inside[..., None]


class ReachMapConstraint:
    """Map constraint: only (point, leg) pairs whose foot target and pre-contact point the grid reaches.

    grid: the legs' ReachGrid (its legs in the policy's order); standoff_m: how far (m) the foot centre stops short
    of the contact, back along the push (ExecutorConfig.contact_standoff_m); precontact_offset_m: how far (m) before
    the foot target the approach starts (legctl's ControllerConfig.precontact_offset); motion_scale_m: the push (m)
    of a unit motion; push_reach_m: how far (m) past the foot target, along the push (at most its length), the grid
    must also reach, at the same crouch level (legctl's ControllerConfig.push_reach; 0: not asked); inner: a map
    constraint applied first (e.g. the tip shield), whose motions are tested and whose mask is combined. An
    observation with no pair left keeps the inner constraint's mask (all pairs without one), so the rollout's true
    test gives up there as before; `fallbacks` counts them.
    """

    def __init__(self, grid: ReachGrid, *, standoff_m: float, precontact_offset_m: float, motion_scale_m: float,
                 push_reach_m: float = 0.0, inner=None):
        for name, value in (("standoff_m", standoff_m), ("precontact_offset_m", precontact_offset_m),
                            ("push_reach_m", push_reach_m)):
            if not (np.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} must be a finite distance >= 0 (m), got {value}")
        if not (np.isfinite(motion_scale_m) and motion_scale_m > 0.0):
            raise ValueError(f"motion_scale_m must be positive, got {motion_scale_m}")
        self.grid = grid
        self.standoff_m = float(standoff_m)
        self.precontact_offset_m = float(precontact_offset_m)
        self.motion_scale_m = float(motion_scale_m)
        self.push_reach_m = float(push_reach_m)
        self.inner = inner
        self.calls = 0  # observations constrained
        self.fallbacks = 0  # observations where the grid allowed no pair

    def settings(self) -> dict:
        """Returns the constraint's settings and its grid's, as train_config.json records them."""
        inner = getattr(self.inner, "settings", None)
        return {"grid": self.grid.settings(), "standoff_m": self.standoff_m,
                "precontact_offset_m": self.precontact_offset_m, "motion_scale_m": self.motion_scale_m,
                "push_reach_m": self.push_reach_m, "inner": inner() if callable(inner) else None}

    def __call__(self, observations: dict[str, torch.Tensor], motion: torch.Tensor):
        """Returns the motions (B, N_o, L, 3) (the inner constraint's, else unchanged) and allowed pairs (B, N_o, L)
        bool for raw batched observations."""
        inner_allowed = None
        if self.inner is not None:
            motion, inner_allowed = self.inner(observations, motion)
        points = observations[OBJECT_POINTS].detach().double()  # (B, N_o, 3)
        push = motion.detach().double() * self.motion_scale_m  # (B, N_o, L, 3)
        length = torch.linalg.norm(push, dim=-1, keepdim=True)
        direction = torch.where(length > 1e-9, push / length.clamp_min(1e-9), torch.zeros_like(push))
        target = points[:, :, None, :] - self.standoff_m * direction
        precontact = target - self.precontact_offset_m * direction
        reached = self.grid.reaches(target) & self.grid.reaches(precontact)  # (B, N_o, L, C)
        if self.push_reach_m > 0.0:
            reached = reached & self.grid.reaches(target + torch.clamp(length, max=self.push_reach_m) * direction)
        allowed = reached.any(dim=-1)  # (B, N_o, L)
        if inner_allowed is not None:
            allowed = allowed & inner_allowed
        empty = ~allowed.reshape(allowed.shape[0], -1).any(dim=1)
        if bool(empty.any()):
            keep = torch.ones_like(allowed) if inner_allowed is None else inner_allowed
            allowed = torch.where(empty[:, None, None], keep, allowed)
        self.calls += int(allowed.shape[0])
        self.fallbacks += int(empty.sum())
        return motion, allowed


def reach_constraint(grid: ReachGrid, executor, inner=None, legs: tuple[str, ...] | None = None) -> ReachMapConstraint:
    """Returns the ReachMapConstraint of `grid` with the standoff, pre-contact offset, push reach and motion scale
    `executor` (a legmanip executor) acts with, around the map constraint `inner` (or none); a grid of other legs
    than `legs` (the policy's, when given) raises ValueError."""
    if legs is not None and tuple(legs) != grid.legs:
        raise ValueError(f"the reach grid tabulates legs {grid.legs}, the policy's are {tuple(legs)}")
    return ReachMapConstraint(grid, standoff_m=executor.config.contact_standoff_m,
                              precontact_offset_m=executor.controller_config.precontact_offset,
                              motion_scale_m=executor.config.motion_scale_m,
                              push_reach_m=executor.controller_config.push_reach, inner=inner)


class ReachMasked(ConstrainedPolicy):
    """A critic-map policy acting under a ReachMapConstraint: it ranks only pairs the grid reaches.

    policy: a pcpolicy.Policy whose location is the critic's; constraint: the ReachMapConstraint (its inner
    constraint, if any, applies too). The networks are shared; only a copy of the policy acts under the mask.
    """

    def __init__(self, policy, constraint: ReachMapConstraint):
        if not isinstance(constraint, ReachMapConstraint):
            raise TypeError(f"ReachMasked acts under a ReachMapConstraint, got {type(constraint).__name__}")
        super().__init__(policy, constraint)
