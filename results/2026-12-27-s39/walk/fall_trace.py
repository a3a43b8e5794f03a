"""Diagnostic: which walks of `legmanip eval --walk-closer` end in a fall, and what the primitives after them do.
`legmanip eval` as it is, with LegManipEnv.walk_closer and step wrapped to print each walk's record and each step's
outcome (stderr).

    python results/2026-12-27-s39/walk/fall_trace.py --task box-push-random --method ours-left-leg \
        --lateral-offset -0.2 -0.1 --walk-closer --episodes 15 --json --out F.json
"""
import json
import sys

import numpy as np

from legmanip import evaluate
from legmanip.env import LegManipEnv

walk, step = LegManipEnv.walk_closer, LegManipEnv.step


def feet_base_xy(env) -> list:
    """Returns the four feet's xy in the base frame (m), FL FR RL RR."""
    from legmanip.executor import robot_model
    from legmanip.geometry import invert

    state = env.scene.sim.state()
    feet = robot_model().foot_positions_world(state.base_pos, state.base_quat, state.q)
    local = (invert(env.scene.base_pose()) @ np.c_[feet, np.ones(4)].T).T[:, :2]
    return np.round(local, 3).tolist()


def traced_walk(self):
    before = feet_base_xy(self)
    record = walk(self)
    record |= {"feet_base_xy_before": before, "feet_base_xy_after": feet_base_xy(self)}
    print("WALK " + json.dumps({"steps": self._steps, **record}), file=sys.stderr, flush=True)
    return record


def traced_step(self, action):
    out = step(self, action)
    info = out[-1]
    print("STEP " + json.dumps({"steps": info["steps"], "fell": info["fell"], "unreachable": info["unreachable"],
                                "flow_cm": round(100 * info["mean_flow_m"], 2),
                                "base_height_m": round(float(self.scene.base_pose()[2, 3]), 3),
                                "reason": info["primitive"]["reason"] if "primitive" in info else ""}),
          file=sys.stderr, flush=True)
    return out


LegManipEnv.walk_closer, LegManipEnv.step = traced_walk, traced_step
sys.exit(evaluate.main(sys.argv[1:]))
