"""Probe: a tracking registration pose source, before it goes into the library.

Usage: [FIT=0.1] python track_probe.py eval --task ... --pose-source registration:METHOD ...
The first observation of an episode takes the task's relative goal (goal pose times the inverse of the start
pose: the command, exact by definition). Every later one registers the observed points to the full scan at the
goal as the paper does, adds one ICP candidate started at the previous estimate, and picks, among the
candidates whose one-sided Chamfer is within FIT of the least, the one that turned least from the previous
estimate (world frame). So a symmetric box keeps the branch it started on.
"""

import os
import sys

import numpy as np

import ptreg
from legmanip import perception
from legmanip.geometry import invert, transform_points

FIT = float(os.environ.get("FIT", "0.1"))
LOG = open(os.environ["LOG"], "w") if os.environ.get("LOG") else None  # per-observation errors against the truth
state = {"scene": None, "world": None}


def angle_deg(rotation):
    return float(np.degrees(np.arccos(np.clip((np.trace(rotation[:3, :3]) - 1) / 2, -1.0, 1.0))))


def relative_goal_base(self, scene, observed_points_base=None):
    base = scene.base_pose()
    if state["scene"] is not scene:
        state["scene"] = scene
        state["world"] = scene.goal_pose @ invert(scene.start_pose)
        return invert(base) @ state["world"] @ base
    observed = np.asarray(observed_points_base, dtype=np.float64)
    target = transform_points(invert(base) @ scene.goal_pose, scene.model_points)
    camera = scene.sim.camera_pose_base("head")[:3, 3]
    prior = invert(base) @ state["world"] @ base
    options = {"camera_position": camera, "chamfer_weight": 1.0} | self.options
    result = ptreg.register(observed, target, method=self.method, **options)
    from_prior = ptreg.register(observed, target, method="icp", camera_position=camera, init=prior)
    candidates = [h.transform for h in result.hypotheses] + [from_prior.transform]
    tree = ptreg.registration.cKDTree(target)
    chamfers = np.asarray([tree.query(transform_points(c, observed))[0].mean() for c in candidates])
    fits = np.flatnonzero(chamfers <= (1 + FIT) * chamfers.min())
    turned = np.asarray([angle_deg(invert(c) @ prior) for c in candidates])
    chosen = candidates[int(fits[np.argmin(turned[fits])])]
    state["world"] = base @ chosen @ invert(base)
    if LOG is not None:
        import json

        truth = perception.GroundTruthPose().relative_goal_base(scene)
        errors = [ptreg.metrics.mean_flow_error(observed, c, truth) for c in candidates]
        LOG.write(json.dumps({"true_angle_deg": angle_deg(truth), "true_turn_deg": angle_deg(invert(truth) @ prior),
                              "chosen_error_m": errors[int(fits[np.argmin(turned[fits])])],
                              "candidates": [[float(e), float(c), float(t), bool(i in fits)] for i, (e, c, t) in
                                             enumerate(zip(errors, chamfers, turned, strict=True))]}) + "\n")
        LOG.flush()
    self.last_result = result
    return chosen


perception.RegistrationPose.relative_goal_base = relative_goal_base

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
