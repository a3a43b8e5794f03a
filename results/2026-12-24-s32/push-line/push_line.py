"""Probe: `legmanip eval` where the learned policy may only push along lines that pass near the object's middle.

Session 32's pose trace: the bundled multi policy's pushes turn the object by 47 deg (median) about the vertical, and
slide it 4.7 cm for a 10.6 cm push. A push whose line passes beside the centre of friction spins the object. Here
a pcpolicy map constraint (set as the Policy's public `map_constraint`, as `legmanip train` sets one) allows only
the (point, leg) pairs whose horizontal push line passes within MAX_OFFSET_M (m) of the object cloud's horizontal
centroid and heads toward it; an observation with no such pair keeps all its pairs (counted). The critic ranks the
rest as before, behind the reachability filter.
Usage: [MAX_OFFSET_M=0.015] python push_line.py eval --task ... (legmanip's arguments)
"""
import os
import sys

import torch

import legmanip.evaluate as evaluate
import pcpolicy
from pcpolicy.spaces import OBJECT_POINTS

MAX_OFFSET_M = float(os.environ.get("MAX_OFFSET_M", "0.015"))


class PushLineConstraint:
    """Map constraint: pairs whose horizontal push line passes within max_offset_m of the cloud's centroid."""

    def __init__(self, max_offset_m: float):
        self.max_offset_m = max_offset_m
        self.decisions = 0
        self.fallbacks = 0

    def __call__(self, observations, motion):
        points = observations[OBJECT_POINTS]  # (B, N_o, 3)
        centre = points[..., :2].mean(dim=1, keepdim=True)  # (B, 1, 2)
        to_centre = (centre - points[..., :2])[:, :, None, :]  # (B, N_o, 1, 2)
        push = motion[..., :2].detach()  # (B, N_o, L, 2)
        length = torch.linalg.norm(push, dim=-1).clamp_min(1e-9)
        along = (to_centre * push).sum(-1) / length  # how far ahead the centroid lies along the push
        offset = (to_centre[..., 0] * push[..., 1] - to_centre[..., 1] * push[..., 0]).abs() / length
        allowed = (offset <= self.max_offset_m) & (along > 0.0)
        empty = ~allowed.flatten(1).any(dim=1)  # (B,)
        self.decisions += int(allowed.shape[0])
        self.fallbacks += int(empty.sum())
        allowed = torch.where(empty[:, None, None], torch.ones_like(allowed), allowed)
        return motion, allowed


_acting_stack = evaluate.acting_stack
constraints = []


def acting_stack(policy, method, env, **kwargs):
    if method == "ours" and isinstance(policy, pcpolicy.Policy):
        policy.map_constraint = PushLineConstraint(MAX_OFFSET_M)
        constraints.append(policy.map_constraint)
    return _acting_stack(policy, method, env, **kwargs)


evaluate.acting_stack = acting_stack

if __name__ == "__main__":
    from legmanip.cli import main
    code = main(sys.argv[1:])
    for c in constraints:
        print(f"push line {c.max_offset_m} m: {c.decisions} decisions, {c.fallbacks} fell back", file=sys.stderr)
    sys.exit(code)
