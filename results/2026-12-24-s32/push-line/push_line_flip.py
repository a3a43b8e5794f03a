"""Probe: push_line.py for the tip-shielded flip policy: once the goal face is up (the shield's own test), the
shield's low, level pushes must also pass within MAX_OFFSET_M of the object cloud's centroid, heading toward it.
Before that (the flip itself) the shield's maps are left as they are. An observation with no pair left keeps the
shield's pairs (counted).
Usage: [MAX_OFFSET_M=0.015] python push_line_flip.py eval --task box-flip-push ... --tip-shield (legmanip's args)
"""
import os
import runpy
import sys
from pathlib import Path

import torch

import legmanip.evaluate as evaluate

PushLineConstraint = runpy.run_path(str(Path(__file__).with_name("push_line.py")), run_name="probe")["PushLineConstraint"]
# push_line.py's import patched evaluate.acting_stack for unshielded policies; undo that, patch the shield's maps
evaluate.acting_stack = evaluate.acting_stack.__globals__["_acting_stack"]
MAX_OFFSET_M = float(os.environ.get("MAX_OFFSET_M", "0.015"))


class ShieldThenLine:
    """The tip shield's constraint, then the push line on the observations whose goal face is up."""

    def __init__(self, shield, line):
        self.shield, self.line, self.fallbacks = shield, line, 0

    def __call__(self, observations, motion):
        motion, allowed = self.shield(observations, motion)
        _, on_line = self.line(observations, motion)
        face_up = self.shield.last_face_up.to(allowed.device)[:, None, None]
        both = allowed & (on_line | ~face_up)
        empty = ~both.flatten(1).any(dim=1)
        self.fallbacks += int(empty.sum())
        return motion, torch.where(empty[:, None, None], allowed, both)


_acting_stack = evaluate.acting_stack
made = []


def acting_stack(policy, method, env, **kwargs):
    stack = _acting_stack(policy, method, env, **kwargs)
    if stack.shield is not None:
        constraint = ShieldThenLine(stack.shield.policy.map_constraint, PushLineConstraint(MAX_OFFSET_M))
        stack.shield.policy.map_constraint = constraint
        made.append(constraint)
    return stack


evaluate.acting_stack = acting_stack

if __name__ == "__main__":
    from legmanip.cli import main
    code = main(sys.argv[1:])
    for c in made:
        print(f"push line {MAX_OFFSET_M} m after the flip: {c.line.decisions} decisions, {c.fallbacks} fell back",
              file=sys.stderr)
    sys.exit(code)
