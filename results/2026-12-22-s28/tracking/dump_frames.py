"""Probe: saves every tracked frame's inputs (observed points, the scan at the goal, priors, camera, truth) to
OUT_DIR/episode_E_frame_F.npz, to study the tracker's picks offline.

Usage: python dump_frames.py OUT_DIR eval --task ... --pose-source tracking ...
"""

import os
import sys

import numpy as np

from legmanip import perception
from legmanip.geometry import invert, transform_points

out_dir = sys.argv.pop(1)
os.makedirs(out_dir, exist_ok=True)
_track = perception.TrackingPose.relative_goal_base
_truth = perception.GroundTruthPose()
counter = {"episode": -1, "frame": 0}


def relative_goal_base(self, scene, observed_points_base=None):
    if self._at_start:
        counter["episode"] += 1
        counter["frame"] = 0
    base = scene.base_pose()
    flip = self._flip_expected
    prior = invert(base) @ self._relative_world @ base
    estimate = _track(self, scene, observed_points_base)
    np.savez(os.path.join(out_dir, f"episode_{counter['episode']}_frame_{counter['frame']}.npz"),
             source=np.asarray(observed_points_base, dtype=np.float64),
             target=transform_points(invert(base) @ scene.goal_pose, scene.model_points),
             prior=prior, truth=_truth.relative_goal_base(scene), estimate=estimate, flip_expected=flip,
             camera=scene.sim.camera_pose_base("head")[:3, 3])
    counter["frame"] += 1
    return estimate


perception.TrackingPose.relative_goal_base = relative_goal_base

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
