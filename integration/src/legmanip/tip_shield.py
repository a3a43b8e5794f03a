"""Keeping a flipped box flipped: once the goal face is up, the learned policy ranks only low, level pushes.

In box-flip-push the bundled policy turns the goal face up at its first step in most episodes, then loses most
of the rest by tipping the box back over: its later pushes keep the flip's lift and land high on a box that now
stands on its narrow side (session 17: 17 of 26 lost proxy episodes ended tipped back). A box standing on its
side slides under a level push 2.5-4 cm up and tips under pushes from 5 cm (session 16's probes).

`TipShieldConstraint` is a pcpolicy map constraint (pcpolicy.maps.MapConstraint): while the goal still asks for a
tilt (goal tilt above `tilt_deg`) it leaves the maps as they are; once the goal face is up, it sets the actor's
motions level (no vertical part) and allows only object points at most `max_contact_height_m` above the cloud's
lowest point. Given to `HybridTD3.map_constraint` it shapes training (rollout, TD target, actor loss: `legmanip
train --tip-shield`); `TipShield` acts with it (`legmanip eval --tip-shield`). The chosen action is still the
critic's best among what the constraint allows.
"""

from __future__ import annotations

import numpy as np
import torch

import pcpolicy
from legmanip.map_constraints import ConstrainedPolicy
from pcpolicy.spaces import GOAL_FLOW, OBJECT_POINTS

#: Defaults of `legmanip train|eval --tip-shield`: goal tilt (deg) under which the goal face counts as up, and the
#: highest contact above the object's lowest point (m) then (session 17's probe setting).
DEFAULT_TILT_DEG = 30.0
DEFAULT_MAX_CONTACT_HEIGHT_M = 0.035


class TipShieldConstraint:
    """Map constraint: once the goal face is up, level motions at low contacts only.

    tilt_deg: the goal tilt (deg) under which the goal face counts as up; max_contact_height_m: how far above the
    object cloud's lowest point (m) a contact may be then. ``last_face_up`` holds (B,) bool of the last call.
    """

    def __init__(self, *, tilt_deg: float = DEFAULT_TILT_DEG,
                 max_contact_height_m: float = DEFAULT_MAX_CONTACT_HEIGHT_M):
        if not (np.isfinite(tilt_deg) and 0.0 < tilt_deg < 90.0):
            raise ValueError(f"tilt_deg must be in (0, 90), got {tilt_deg}")
        if not (np.isfinite(max_contact_height_m) and max_contact_height_m > 0.0):
            raise ValueError(f"max_contact_height_m must be positive, got {max_contact_height_m}")
        self.tilt_deg = float(tilt_deg)
        self.max_contact_height_m = float(max_contact_height_m)
        self.last_face_up: torch.Tensor | None = None

    def settings(self) -> dict:
        """Returns the settings, as eval JSON and train_config.json record them."""
        return {"tilt_deg": self.tilt_deg, "max_contact_height_m": self.max_contact_height_m}

    def __call__(self, observations: dict[str, torch.Tensor], motion: torch.Tensor):
        """Returns the motions (B, N_o, L, 3) and allowed pairs (B, N_o, L) bool for raw batched observations."""
        points, flow = observations[OBJECT_POINTS], observations[GOAL_FLOW]
        face_up = pcpolicy.goal_tilt_deg_batch(points, flow) <= self.tilt_deg  # (B,)
        self.last_face_up = face_up.detach().cpu()
        horizontal = motion[..., :2]
        # a motion with only a vertical part has nothing left: push along the goal flow's horizontal part there
        flat = torch.linalg.norm(horizontal.detach(), dim=-1, keepdim=True) < 1e-3
        toward = flow[..., :2] / torch.linalg.norm(flow[..., :2], dim=-1, keepdim=True).clamp_min(1e-9)
        horizontal = torch.where(flat, 0.5 * toward[:, :, None, :].expand_as(horizontal), horizontal)
        level = torch.cat([horizontal, torch.zeros_like(motion[..., 2:])], dim=-1)
        shielded = torch.where(face_up[:, None, None, None], level, motion)
        height = points[..., 2] - points[..., 2].min(dim=1, keepdim=True).values  # (B, N_o)
        low = (height <= self.max_contact_height_m)[..., None].expand(motion.shape[:-1])
        allowed = torch.where(face_up[:, None, None], low, torch.ones_like(low))
        return shielded, allowed


class TipShield(ConstrainedPolicy):
    """A critic-map policy acting under `TipShieldConstraint`: once the goal face is up, only low, level pushes.

    policy: a pcpolicy.Policy whose location is the critic's (not the random-location baseline); tilt_deg,
    max_contact_height_m: as TipShieldConstraint. The maps come from one pass of each network.
    """

    def __init__(self, policy, *, tilt_deg: float = DEFAULT_TILT_DEG,
                 max_contact_height_m: float = DEFAULT_MAX_CONTACT_HEIGHT_M):
        super().__init__(policy, TipShieldConstraint(tilt_deg=tilt_deg, max_contact_height_m=max_contact_height_m))
        self.tilt_deg = self.constraint.tilt_deg
        self.max_contact_height_m = self.constraint.max_contact_height_m
        self.shielded = 0  # decisions taken with the goal face up (low, level pushes only)
        self.acts = 0  # decisions (scored_maps calls)
        self.last_shielded = False  # whether the last scored_maps call shielded

    def scored_maps(self, observation: pcpolicy.Observation) -> tuple[np.ndarray, np.ndarray]:
        """Returns scores (N_o, L) and motions (N_o, L, 3): the policy's maps, or, with the goal face up, level
        motions scored by the critic with points above the contact height at -inf."""
        maps = super().scored_maps(observation)
        self.last_shielded = bool(self.constraint.last_face_up[0])
        self.acts += 1  # one decision per call (act, or a ReachabilityFilter acting over these maps)
        self.shielded += int(self.last_shielded)
        return maps

    def stats(self) -> dict:
        """Returns the counters: decisions (scored_maps calls), and those taken with the goal face up."""
        return {"acts": self.acts, "shielded": self.shielded}
