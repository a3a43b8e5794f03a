"""Probe: logs legmanip's TrackingPose (as shipped) at every frame against the simulator's pose.

Usage: python tracking_trace.py OUT.jsonl eval --task ... --pose-source tracking ...
Each line: the true rotation of T_goal_current and its turn since the tracker's last estimate (deg), the pick's
flow error (m), and every candidate as [flow error (m), one-sided Chamfer (m), score (deg; inf: no fit), index].
"""

import json
import sys

import numpy as np

import ptreg
from legmanip import perception
from legmanip.geometry import invert

out = open(sys.argv.pop(1), "w")
_track = perception.TrackingPose.relative_goal_base
_truth = perception.GroundTruthPose()


def angle_deg(transform):
    return float(np.degrees(np.arccos(np.clip((np.trace(transform[:3, :3]) - 1) / 2, -1.0, 1.0))))


def relative_goal_base(self, scene, observed_points_base=None):
    base = scene.base_pose()
    prior = invert(base) @ self._relative_world @ base if self._relative_world is not None else np.eye(4)
    estimate = _track(self, scene, observed_points_base)
    truth = _truth.relative_goal_base(scene)
    points = np.asarray(observed_points_base, dtype=np.float64)
    line = {"true_angle_deg": angle_deg(truth), "true_turn_deg": angle_deg(truth @ invert(prior)),
            "chosen_error_m": ptreg.metrics.mean_flow_error(points, estimate, truth)}
    if self.last_result is not None:
        line["candidates"] = [[ptreg.metrics.mean_flow_error(points, h.transform, truth), h.chamfer, h.score, h.index]
                              for h in self.last_result.hypotheses]
    out.write(json.dumps(line) + "\n")
    out.flush()
    return estimate


perception.TrackingPose.relative_goal_base = relative_goal_base

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
