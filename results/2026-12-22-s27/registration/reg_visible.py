"""Probe: ranks registration hypotheses by a visibility-aware Chamfer, and logs every rule's error.

Usage: ACT=RULE python reg_visible.py OUT.jsonl eval --task ... --pose-source registration:METHOD ...
At every observation the hypotheses of ptreg.register (as legmanip calls it) are rescored. The one-sided
Chamfer (observed points -> full model) cannot tell an observed face from the same face slid along a larger
one; the visible Chamfer adds the other direction, from the model's camera-visible points (hidden-point
removal at the hypothesis) to the observed points. ACT picks the rule whose estimate the policy acts on:
"now" (ptreg's ranks as legmanip calls it), "visible" (least visible Chamfer), "visible+flow" (paper's
rank sum, flow rank + visible-Chamfer rank), "angle" (among the fits, visible Chamfer within 20 % of the least,
the least rotation: the paper's "flow distance favours minimal rotational adjustment", taken literally),
"track" (among the fits, the least rotation from the previous observation's pick, world frame; the first
observation of an episode as "angle"). Each line logs, per rule, the flow error against the truth (m).
"""

import json
import os
import sys

import numpy as np
from scipy.spatial import cKDTree

import ptreg
from legmanip import perception
from legmanip.geometry import invert, transform_points

out = open(sys.argv.pop(1), "w")
act = os.environ.get("ACT", "now")
_register = perception.RegistrationPose.relative_goal_base
_truth = perception.GroundTruthPose()


def visible_chamfer(observed, target, transform, camera):
    """Mean of the two one-sided distances: observed -> model, and the model's visible points -> observed."""
    moved = transform_points(transform, observed)
    forward = cKDTree(target).query(moved)[0].mean()
    model_in_observed = transform_points(invert(transform), target)
    visible = model_in_observed[ptreg.hidden_point_removal(model_in_observed, camera)]
    backward = cKDTree(observed).query(visible)[0].mean()
    return 0.5 * (forward + backward), forward, backward


def angle_deg(rotation):
    return float(np.degrees(np.arccos(np.clip((np.trace(rotation[:3, :3]) - 1) / 2, -1.0, 1.0))))


previous = {"scene": None, "world": None}


def ranks(values):
    return np.argsort(np.argsort(values, kind="stable"), kind="stable")


def relative_goal_base(self, scene, observed_points_base=None):
    estimate = _register(self, scene, observed_points_base)
    truth = _truth.relative_goal_base(scene)
    observed = np.asarray(observed_points_base, dtype=np.float64)
    goal_in_base = invert(scene.base_pose()) @ scene.goal_pose
    target = transform_points(goal_in_base, scene.model_points)
    camera = scene.sim.camera_pose_base("head")[:3, 3]
    hypotheses = self.last_result.hypotheses
    scores = np.asarray([visible_chamfer(observed, target, h.transform, camera) for h in hypotheses])
    flows = np.asarray([h.flow for h in hypotheses])
    errors = np.asarray([ptreg.metrics.mean_flow_error(observed, h.transform, truth) for h in hypotheses])
    fits = np.flatnonzero(scores[:, 0] <= 1.2 * scores[:, 0].min())
    angles = np.asarray([angle_deg(h.transform) for h in hypotheses])
    base = scene.base_pose()
    worlds = [base @ h.transform @ invert(base) for h in hypotheses]
    by_angle = int(fits[np.argmin(angles[fits])])
    if previous["scene"] is scene and previous["world"] is not None:
        moved = np.asarray([angle_deg(invert(w) @ previous["world"]) for w in worlds])
        by_track = int(fits[np.argmin(moved[fits])])
    else:
        by_track = by_angle
    previous_scene_was_other = previous["scene"] is not scene
    previous["scene"] = scene
    chosen = {
        "now": self.last_result.chosen,
        "visible": int(np.argmin(scores[:, 0])),
        "visible+flow": int(np.lexsort((scores[:, 0], ranks(flows) + ranks(scores[:, 0])))[0]),
        "angle": by_angle,
        "track": by_track,
    }
    previous["world"] = worlds[chosen[act]] if act != "now" else base @ estimate @ invert(base)
    out.write(json.dumps({
        "object": scene.object_name, "true_angle_deg": angle_deg(truth), "true_flow_m": ptreg.metrics.mean_flow(observed, truth),
        "best_error_m": float(errors.min()), "errors_m": {k: float(errors[i]) for k, i in chosen.items()},
        "episode_start": previous_scene_was_other,
        "worlds": [np.round(w, 6).tolist() for w in worlds],
        "hypotheses": [[float(f), *map(float, s), float(e), float(a)] for f, s, e, a in zip(flows, scores, errors, angles, strict=True)],
    }) + "\n")
    out.flush()
    return estimate if act == "now" else hypotheses[chosen[act]].transform


perception.RegistrationPose.relative_goal_base = relative_goal_base

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
