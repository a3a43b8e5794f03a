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


def traced_walk(self):
    record = walk(self)
    print("WALK " + json.dumps({"steps": self._steps, **record}), file=sys.stderr, flush=True)
    return record


def traced_step(self, action):
    out = step(self, action)
    info = out[-1]
    print("STEP " + json.dumps({"steps": info["steps"], "fell": info["fell"], "unreachable": info["unreachable"],
                                "flow_cm": round(100 * info["mean_flow_m"], 2),
                                "base_height_m": round(float(self.scene.base_pose()[2, 3]), 3),
                                "reason": info["primitive"]["reason"] if "primitive" in info else "",
                                "feet_base_xy": np.round(self.scene.sim.state().foot_positions_base[:, :2], 3).tolist()
                                if hasattr(self.scene.sim.state(), "foot_positions_base") else None}),
          file=sys.stderr, flush=True)
    return out


LegManipEnv.walk_closer, LegManipEnv.step = traced_walk, traced_step
sys.exit(evaluate.main(sys.argv[1:]))
