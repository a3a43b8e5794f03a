"""Probe: logs legmanip's TrackingPose at every frame against the simulator's pose, with the flip expectation.

Usage: python flip_trace.py OUT.jsonl eval --task box-flip-push ... --pose-source tracking ...
Each line: episode start or not; whether a flip was expected for this frame; the truth's tilt left to the goal and
its turn since the last estimate (deg); the pick's flow error (m); every candidate as [flow error (m), one-sided
Chamfer (m), score (deg; inf: no fit), index].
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


def tilt_deg(transform):
    return float(np.degrees(np.arccos(np.clip(transform[2, 2], -1.0, 1.0))))


def relative_goal_base(self, scene, observed_points_base=None):
    base = scene.base_pose()
    start = self._at_start
    flip = self._flip_expected
    prior = invert(base) @ self._relative_world @ base
    estimate = _track(self, scene, observed_points_base)
    truth = _truth.relative_goal_base(scene)
    points = np.asarray(observed_points_base, dtype=np.float64)
    line = {"start": start, "flip_expected": flip, "true_tilt_deg": tilt_deg(truth), "true_angle_deg": angle_deg(truth),
            "true_turn_deg": angle_deg(truth @ invert(prior)),
            "chosen_error_m": ptreg.metrics.mean_flow_error(points, estimate, truth)}
    if not start and self.last_result is not None:
        line["candidates"] = [[ptreg.metrics.mean_flow_error(points, h.transform, truth), h.chamfer, h.score, h.index]
                              for h in self.last_result.hypotheses]
    out.write(json.dumps(line) + "\n")
    out.flush()
    return estimate


perception.TrackingPose.relative_goal_base = relative_goal_base

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
