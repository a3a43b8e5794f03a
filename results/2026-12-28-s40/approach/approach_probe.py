"""Diagnostic: does the foot's way in to the chosen contact pass through the object, and what does such a step do?
`legmanip eval` as it is, with LegManipEnv.step wrapped to print (stderr) one JSON line a step (base frame, m):
whether the straight approach (lifted foot -> pre-contact point, as legctl plans it without approach clearance)
passes within a foot radius of an observed object point away from the contact, the commanded push, the object's
motion and the flow before and after.

    python results/2026-12-28-s40/approach/approach_probe.py --task multi-push-random --method ours \
        --episodes 40 --json --out F.json 2> F.log
"""
import json
import sys

import numpy as np

import legctl
import pcpolicy
from legmanip import evaluate
from legmanip.env import LegManipEnv
from legmanip.executor import robot_model

CFG = legctl.ControllerConfig()
step = LegManipEnv.step
MODEL = robot_model()


def approach_hits(points: np.ndarray, foot: np.ndarray, target: np.ndarray, direction: np.ndarray) -> int:
    """Object points (N, 3) within a foot radius of the straight way in, lifted foot -> pre-contact, leaving out
    the points within 2.5 cm of the foot's target (those it is meant to touch)."""
    lift = foot + np.array([0.0, 0.0, CFG.lift_height])
    pre = target - CFG.precontact_offset * direction
    s = np.linspace(0.0, 1.0, 41)[:, None]
    path = lift + s * (pre - lift)
    near = np.linalg.norm(points - target, axis=1) > 0.025
    d = np.linalg.norm(points[near][:, None, :] - path[None], axis=2).min(axis=1)
    return int((d < CFG.foot_radius).sum())


def traced_step(self, action):
    scene = self.scene
    base = scene.base_pose()
    decoded = pcpolicy.spaces.decode_action(action, self.config.legs, self.config.perception.n_object)
    obs = self._observation
    contact = decoded.contact_point(obs).astype(np.float64)
    push = np.asarray(decoded.motion, dtype=np.float64) * self.executor_config.motion_scale_m
    direction = push / max(np.linalg.norm(push), 1e-9)
    target = contact - self.executor_config.contact_standoff_m * direction
    state = self.robot_state()
    feet_b = MODEL.foot_positions_base(state.q)
    foot = feet_b[MODEL.leg_index(decoded.leg)]
    hits = approach_hits(obs.object_points.astype(np.float64), foot, target, direction)
    centroid = obs.object_points.mean(axis=0)
    before_w = scene.object_pose()[:3, 3].copy()
    flow_before = self.mean_flow()
    out = step(self, action)
    moved_b = base[:3, :3].T @ (scene.object_pose()[:3, 3] - before_w)
    info = out[-1]
    print("STEP " + json.dumps({
        "step": info["steps"], "leg": decoded.leg, "hits": hits,
        "far_side": bool(contact[0] > centroid[0] and push[0] < 0),
        "contact": np.round(contact, 3).tolist(), "centroid": np.round(centroid, 3).tolist(),
        "push": np.round(push, 3).tolist(), "moved": np.round(moved_b, 3).tolist(),
        "foot": np.round(foot, 3).tolist(),
        "flow_before_cm": round(100 * flow_before, 2), "flow_after_cm": round(100 * info["mean_flow_m"], 2),
        "unreachable": bool(info["unreachable"]), "fell": bool(info["fell"]), "primitive": info.get("primitive")}), file=sys.stderr)
    return out


LegManipEnv.step = traced_step
sys.exit(evaluate.main(sys.argv[1:]))
