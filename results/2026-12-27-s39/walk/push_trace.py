"""Diagnostic: where each step pushes and where the object goes, around the walks of `legmanip eval --walk-closer`.
`legmanip eval` as it is, with LegManipEnv.walk_closer and step wrapped to print (stderr), in the world frame (m):
how far a walk moved the object, and per step the object's offset to its goal, the commanded push and the object's
motion.

    python results/2026-12-27-s39/walk/push_trace.py --task box-push-random --method planning --walk-closer \
        --episodes 1 --json --out F.json
"""
import sys

import numpy as np

import pcpolicy
from legmanip import evaluate
from legmanip.env import LegManipEnv

walk, step = LegManipEnv.walk_closer, LegManipEnv.step


def traced_walk(self):
    before = self.scene.object_pose()[:3, 3].copy()
    record = walk(self)
    print("WALK moved the object by", np.round(self.scene.object_pose()[:3, 3] - before, 4), file=sys.stderr)
    return record


def traced_step(self, action):
    scene = self.scene
    before, goal, base = scene.object_pose()[:3, 3].copy(), scene.goal_pose[:3, 3], scene.base_pose()
    decoded = pcpolicy.spaces.decode_action(action, self.config.legs, self.config.perception.n_object)
    push = base[:3, :3] @ (np.asarray(decoded.motion) * self.executor_config.motion_scale_m)
    out = step(self, action)
    moved = scene.object_pose()[:3, 3] - before
    print("STEP", out[-1]["steps"], "to goal", np.round((goal - before)[:2], 3), "push", np.round(push[:2], 3),
          "moved", np.round(moved[:2], 3), "flow cm", round(100 * out[-1]["mean_flow_m"], 1), file=sys.stderr)
    return out


LegManipEnv.walk_closer, LegManipEnv.step = traced_walk, traced_step
sys.exit(evaluate.main(sys.argv[1:]))
