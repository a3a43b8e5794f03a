"""Probe: where the shipped flip ranker (round 1) loses against the best candidate, on the states it visits itself
(round-2 labels, collected going on from its choice at caution 0). Prints one JSON line per phase.

Usage: python r1_regret.py RANKER.pt LABELS.npz ...
"""
import json
import sys

import numpy as np
import torch

from legmanip import rerank

members = rerank.load_rankers(sys.argv[1])
labels = rerank.load_labels(sys.argv[2:])
valid = labels["cand_valid"].astype(bool)
flow = np.where(valid, labels["cand_flow"], np.inf)
score = flow + 0.10 * rerank._unflipped(labels["cand_tilt"], valid)
features = torch.as_tensor(rerank.candidate_features(labels["object_points"], labels["goal_flow"], labels["cand_point"],
                                                     labels["cand_motion"], labels["cand_leg"],
                                                     motion_scale_m=labels["motion_scale_m"]))
with torch.no_grad():
    predicted = np.stack([np.where(valid, r(features).numpy(), -1e6) for r in members])
pick = rerank.cautious_pick(predicted, caution=0.0)
rows = np.arange(len(pick))
regret = 100 * (score[rows, pick] - score.min(1))
own = 100 * (score[:, 0] - score.min(1))
flipped = labels["tilt_before"] < 45
near = labels["flow_before"] < 0.06
wins = flow < 0.03
for name, mask in (("unflipped", ~flipped), ("flipped, 6 cm or more", flipped & ~near), ("flipped, under 6 cm", flipped & near)):
    r = regret[mask]
    print(json.dumps({"phase": name, "states": int(mask.sum()), "regret_cm_mean": round(float(r.mean()), 2),
                      "regret_cm_median": round(float(np.median(r)), 2),
                      "share_of_regret_from_states_over_5cm": round(float(r[r > 5].sum() / max(r.sum(), 1e-9)), 2),
                      "states_over_5cm": int((r > 5).sum()), "own_pick_regret_cm_mean": round(float(own[mask].mean()), 2),
                      "win_available": int(wins[mask].any(1).sum()), "win_picked": int(wins[mask][np.arange(mask.sum()), pick[mask]].sum()),
                      "win_own_pick": int(wins[mask, 0].sum())}))
