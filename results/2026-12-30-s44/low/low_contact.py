"""A screen's map constraint (`legmanip eval --map-constraint low_contact:LowContact`, with this folder on
PYTHONPATH): contacts only in the lower part of the object cloud, motions as they are.

The multi policy's seed-0 losses (multi/failures.txt) mostly tip the object over. Session 33's tip shield for the
multi policy (contacts at most 3.5 cm above the lowest point, level motions) made many contacts unreachable and lost.
This one asks for less: points at most `fraction` of the cloud's height above its lowest point (at least `min_m`),
and leaves the push as the actor gave it. An observation with no such pair keeps every pair (`fallbacks`).
"""

from __future__ import annotations

import numpy as np
import torch

from pcpolicy.spaces import OBJECT_POINTS


class LowContact:
    """Map constraint: pairs at object points in the lower `fraction` of the cloud's height (at least `min_m`, m,
    above its lowest point); motions unchanged."""

    def __init__(self, fraction: float = 0.4, min_m: float = 0.015):
        if not (np.isfinite(fraction) and 0.0 < fraction <= 1.0):
            raise ValueError(f"fraction must be in (0, 1], got {fraction}")
        if not (np.isfinite(min_m) and min_m >= 0.0):
            raise ValueError(f"min_m must be a distance >= 0 (m), got {min_m}")
        self.fraction, self.min_m = float(fraction), float(min_m)
        self.calls = 0
        self.fallbacks = 0

    def settings(self) -> dict:
        """Returns the settings, as the eval JSON records them."""
        return {"fraction": self.fraction, "min_m": self.min_m}

    def stats(self) -> dict:
        """Returns the counters: observations constrained, and those that kept every pair."""
        return {"observations": self.calls, "fallbacks": self.fallbacks}

    def __call__(self, observations: dict[str, torch.Tensor], motion: torch.Tensor):
        """Returns the motions (B, N_o, L, 3) unchanged and the allowed pairs (B, N_o, L) bool for raw batched
        observations (object points (B, N_o, 3), robot base frame, m)."""
        z = observations[OBJECT_POINTS][..., 2]
        lowest = z.min(dim=1, keepdim=True).values
        limit = torch.clamp((z.max(dim=1, keepdim=True).values - lowest) * self.fraction, min=self.min_m)
        allowed = ((z - lowest) <= limit)[..., None].expand(motion.shape[:-1])
        empty = ~allowed.flatten(1).any(dim=1)
        self.calls += int(allowed.shape[0])
        self.fallbacks += int(empty.sum())
        return motion, torch.where(empty[:, None, None], torch.ones_like(allowed), allowed)
