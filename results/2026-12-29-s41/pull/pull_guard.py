"""Screen: a map constraint that rules out pulls, pushes that move the object back toward the robot.

Session 41's flip probe (results/2026-12-29-s41/flip/flip_probe.py, seed 11, walking closer): of 165 steps, the
26 whose push pointed back (x < -1 cm, base frame) left the goal flow 1.25 cm worse on average (17 worse), and the
first push after a walk was often such a pull from the far side, whose foot's way in shoved the object 5-14 cm
forward. Session 40's probes (held place) show the same on all four tasks. Plugged in with
`legmanip eval --map-constraint pull_guard:PullGuard` (this folder on PYTHONPATH).
"""

from __future__ import annotations

import numpy as np
import torch


class PullGuard:
    """Map constraint: pairs whose motion's forward (base x) component is at least -`max_backward` (motion units,
    before the executor's motion scale). An observation with no such pair keeps every pair (`fallbacks`)."""

    def __init__(self, max_backward: float = 0.1):
        if not (np.isfinite(max_backward) and max_backward >= 0.0):
            raise ValueError(f"max_backward must be >= 0, got {max_backward}")
        self.max_backward = float(max_backward)
        self.calls = 0
        self.fallbacks = 0

    def settings(self) -> dict:
        return {"max_backward": self.max_backward}

    def stats(self) -> dict:
        return {"observations": self.calls, "fallbacks": self.fallbacks}

    def __call__(self, observations: dict[str, torch.Tensor], motion: torch.Tensor):
        allowed = motion[..., 0].detach() >= -self.max_backward  # (B, N_o, L)
        empty = ~allowed.flatten(1).any(dim=1)
        self.calls += int(allowed.shape[0])
        self.fallbacks += int(empty.sum())
        return motion, torch.where(empty[:, None, None], torch.ones_like(allowed), allowed)
