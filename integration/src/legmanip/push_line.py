"""Pushes along lines that pass near the object's middle: a map constraint to plug in with `--map-constraint`.

Session 32's pose trace: the bundled multi policy's pushes turn the object by 47° (median) about the vertical and
slide it 4.7 cm for a 10.6 cm push; a push whose line passes beside the centre of friction spins the object.
`PushLineConstraint` allows only the (point, leg) pairs whose horizontal push line passes within `max_offset_m` of
the object cloud's horizontal centroid and heads toward it. At test time alone it halves the turn but wins no more
episodes (session 32: 274 of 400 against 274); `legmanip train --map-constraint
legmanip.push_line:PushLineConstraint` trains under it.
"""

from __future__ import annotations

import numpy as np
import torch

from pcpolicy.spaces import OBJECT_POINTS

#: Session 32's setting: the push line passes within 1.5 cm of the centroid.
DEFAULT_MAX_OFFSET_M = 0.015


class PushLineConstraint:
    """Map constraint: pairs whose horizontal push line passes within `max_offset_m` (m) of the object cloud's
    horizontal centroid, heading toward it. An observation with no such pair keeps every pair (`fallbacks` counts
    them); motions are left as they are."""

    def __init__(self, max_offset_m: float = DEFAULT_MAX_OFFSET_M):
        if not (np.isfinite(max_offset_m) and max_offset_m > 0.0):
            raise ValueError(f"max_offset_m must be a positive distance (m), got {max_offset_m}")
        self.max_offset_m = float(max_offset_m)
        self.calls = 0  # observations constrained
        self.fallbacks = 0  # observations with no pair on a line near the centroid

    def settings(self) -> dict:
        """Returns the settings, as eval JSON and train_config.json record them."""
        return {"max_offset_m": self.max_offset_m}

    def stats(self) -> dict:
        """Returns the counters: observations constrained, and those that kept every pair."""
        return {"observations": self.calls, "fallbacks": self.fallbacks}

    def __call__(self, observations: dict[str, torch.Tensor], motion: torch.Tensor):
        """Returns the motions (B, N_o, L, 3) unchanged and the allowed pairs (B, N_o, L) bool for raw batched
        observations (object points (B, N_o, 3), robot base frame, m)."""
        points = observations[OBJECT_POINTS]
        to_centre = (points[..., :2].mean(dim=1, keepdim=True) - points[..., :2])[:, :, None, :]  # (B, N_o, 1, 2)
        push = motion[..., :2].detach()  # (B, N_o, L, 2)
        length = torch.linalg.norm(push, dim=-1).clamp_min(1e-9)
        ahead = (to_centre * push).sum(-1) / length  # how far ahead along the push the centroid lies
        offset = (to_centre[..., 0] * push[..., 1] - to_centre[..., 1] * push[..., 0]).abs() / length
        allowed = (offset <= self.max_offset_m) & (ahead > 0.0)
        empty = ~allowed.flatten(1).any(dim=1)  # (B,)
        self.calls += int(allowed.shape[0])
        self.fallbacks += int(empty.sum())
        return motion, torch.where(empty[:, None, None], torch.ones_like(allowed), allowed)
