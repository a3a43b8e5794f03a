"""Probe: `legmanip eval` where the learned policy's push is no longer than CAP_RATIO times the goal flow at its
contact point (horizontal parts; at least MIN_CM cm), so that a push near the goal does not carry the object past
it (session 31's trace: 5 of 18 lost episodes pushed the object out of reach in 1-2 steps). A pcpolicy map
constraint set as the Policy's public `map_constraint`: it rescales the actor's motions (all three components)
before the critic scores them; every pair stays allowed.
Usage: [CAP_RATIO=1.5] [MIN_CM=2] python push_cap.py eval --task ... (legmanip's arguments)
"""
import os
import sys

import torch

import legmanip.evaluate as evaluate
import pcpolicy
from pcpolicy.spaces import GOAL_FLOW

CAP_RATIO = float(os.environ.get("CAP_RATIO", "1.5"))
MIN_M = float(os.environ.get("MIN_CM", "2")) / 100.0
MOTION_SCALE_M = 0.12  # ExecutorConfig.motion_scale_m of every task


class PushCapConstraint:
    """Map constraint: horizontal push length <= max(CAP_RATIO |goal flow_xy| at the point, MIN_M)."""

    def __init__(self):
        self.capped = 0
        self.pairs = 0

    def __call__(self, observations, motion):
        flow = observations[GOAL_FLOW][..., :2]  # (B, N_o, 2), m
        cap_m = torch.clamp(CAP_RATIO * torch.linalg.norm(flow, dim=-1), min=MIN_M)[:, :, None]  # (B, N_o, 1)
        push_m = torch.linalg.norm(motion[..., :2].detach(), dim=-1) * MOTION_SCALE_M  # (B, N_o, L)
        scale = torch.clamp(cap_m / push_m.clamp_min(1e-9), max=1.0)
        self.capped += int((scale < 1.0).sum())
        self.pairs += int(scale.numel())
        return motion * scale[..., None], torch.ones(motion.shape[:-1], dtype=torch.bool, device=motion.device)


_acting_stack = evaluate.acting_stack
made = []


def acting_stack(policy, method, env, **kwargs):
    if method == "ours" and isinstance(policy, pcpolicy.Policy):
        if abs(env.executor_config.motion_scale_m - MOTION_SCALE_M) > 1e-9:
            raise ValueError(f"push_cap.py assumes motion_scale_m {MOTION_SCALE_M}")
        policy.map_constraint = PushCapConstraint()
        made.append(policy.map_constraint)
    return _acting_stack(policy, method, env, **kwargs)


evaluate.acting_stack = acting_stack

if __name__ == "__main__":
    from legmanip.cli import main
    code = main(sys.argv[1:])
    for c in made:
        print(f"push cap {CAP_RATIO} x flow (min {MIN_M} m): {c.capped} of {c.pairs} pairs capped", file=sys.stderr)
    sys.exit(code)
