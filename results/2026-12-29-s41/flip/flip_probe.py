"""Diagnostic: what happens in the box-flip-push episodes that walk? `legmanip eval` as it is, with
LegManipEnv.step and LegManipEnv.walk_closer wrapped to print (stderr) one JSON line each: the step (or walk), the
flow before and after, the object's rotation error to its goal pose (deg), its tilt from upright (deg), its
position in the base frame before and after (m), and the push commanded.

    python results/2026-12-29-s41/flip/flip_probe.py --task box-flip-push --method ours --seed 11 \
        --episodes 40 --json --out F.json 2> F.log
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip import evaluate
from legmanip.env import LegManipEnv
from legmanip.geometry import invert

step, walk_closer = LegManipEnv.step, LegManipEnv.walk_closer


def angle_deg(rotation: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0))))


def pose_record(env) -> dict:
    scene = env.scene
    obj, goal, base = scene.object_pose(), scene.goal_pose, scene.base_pose()
    tilt = float(np.degrees(np.arccos(np.clip(obj[2, 2], -1.0, 1.0))))  # object z axis from world z
    return {"goal_error_deg": round(angle_deg(goal[:3, :3].T @ obj[:3, :3]), 1), "tilt_deg": round(tilt, 1),
            "object_base": np.round((invert(base) @ obj)[:3, 3], 3).tolist(),
            "flow_cm": round(100 * env.mean_flow(), 2)}


def traced_step(self, action):
    decoded = pcpolicy.spaces.decode_action(action, self.config.legs, self.config.perception.n_object)
    before = pose_record(self)
    push = np.asarray(decoded.motion, dtype=np.float64) * self.executor_config.motion_scale_m
    contact = decoded.contact_point(self._observation).astype(np.float64)
    out = step(self, action)
    info = out[-1]
    print("STEP " + json.dumps({"step": info["steps"], "leg": decoded.leg, "before": before,
                                "after": pose_record(self), "contact": np.round(contact, 3).tolist(),
                                "push": np.round(push, 3).tolist(), "unreachable": bool(info["unreachable"]),
                                "fell": bool(info["fell"])}), file=sys.stderr)
    return out


def traced_walk(self):
    before = pose_record(self)
    walk = walk_closer(self)
    print("WALK " + json.dumps({"steps_so_far": self._steps, "before": before, "after": pose_record(self),
                                "fell": walk["fell"], "lost_sight": walk["lost_sight"], "event": walk["event"]}),
          file=sys.stderr)
    return walk


LegManipEnv.step, LegManipEnv.walk_closer = traced_step, traced_walk
sys.exit(evaluate.main(sys.argv[1:]))
