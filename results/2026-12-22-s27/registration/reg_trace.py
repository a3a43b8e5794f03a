"""Probe: logs, at every observation, the registered goal transform against the simulator's.

Usage: python reg_trace.py OUT.jsonl eval --task ... --pose-source registration:METHOD ...
Each line: the call's index, the chosen hypothesis' flow error against the ground truth (mean over the
observed points, m), the best hypothesis' error, their indices and scores, and the object's true offset to
its goal, and every hypothesis as [flow, one-sided Chamfer, flow error] (m), so that ranking rules can be
compared offline on the same candidates. Says whether registration fails by generating no right candidate or by ranking a wrong one first.
"""

import json
import sys

import numpy as np

import ptreg
from legmanip import perception

out_path = sys.argv.pop(1)
out = open(out_path, "w")
_register = perception.RegistrationPose.relative_goal_base
_truth = perception.GroundTruthPose()
count = [0]


def relative_goal_base(self, scene, observed_points_base=None):
    estimate = _register(self, scene, observed_points_base)
    truth = _truth.relative_goal_base(scene)
    points = np.asarray(observed_points_base, dtype=np.float64)
    result = self.last_result
    errors = [ptreg.metrics.mean_flow_error(points, h.transform, truth) for h in result.hypotheses]
    best = int(np.argmin(errors))
    true_flow = ptreg.metrics.mean_flow(points, truth)
    out.write(json.dumps({
        "call": count[0], "object": scene.object_name, "n_points": len(points),
        "true_flow_m": true_flow, "chosen": result.chosen, "chosen_error_m": errors[result.chosen],
        "best": best, "best_error_m": errors[best],
        "chosen_score": result.hypotheses[result.chosen].score, "best_score": result.hypotheses[best].score,
        "chosen_chamfer": result.hypotheses[result.chosen].chamfer, "best_chamfer": result.hypotheses[best].chamfer,
        "fitness": result.fitness,
        "hypotheses": [[h.flow, h.chamfer, e] for h, e in zip(result.hypotheses, errors, strict=True)],
    }) + "\n")
    out.flush()
    count[0] += 1
    return estimate


perception.RegistrationPose.relative_goal_base = relative_goal_base

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
