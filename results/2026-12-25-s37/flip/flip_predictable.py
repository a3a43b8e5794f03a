"""Probe: in unflipped states, how well do the ranker's candidate features predict whether a candidate flips the box
(goal tilt under 45 deg after it)? An MLP classifier fitted on rounds 0-1, scored (ROC AUC) on round 2's states.

Usage: python flip_predictable.py FIT.npz,... TEST.npz,...
"""
import json
import sys

import numpy as np
import torch
from torch import nn

from legmanip import rerank


def flips(paths):
    labels = rerank.load_labels(paths)
    valid = labels["cand_valid"].astype(bool)
    x = rerank.candidate_features(labels["object_points"], labels["goal_flow"], labels["cand_point"],
                                  labels["cand_motion"], labels["cand_leg"], motion_scale_m=labels["motion_scale_m"])
    unflipped_state = labels["tilt_before"] >= 45
    mask = valid & unflipped_state[:, None]
    y = (np.where(valid, labels["cand_tilt"], 90.0) < 45)
    return x[mask], y[mask].astype(np.float32), mask, y


def auc(score, y):
    order = np.argsort(score)
    ranks = np.empty(len(score))
    ranks[order] = np.arange(1, len(score) + 1)
    pos = y > 0.5
    return float((ranks[pos].sum() - pos.sum() * (pos.sum() + 1) / 2) / (pos.sum() * (~pos).sum()))


xf, yf, _, _ = flips(sys.argv[1].split(","))
xt, yt, mask_t, y_full = flips(sys.argv[2].split(","))
torch.manual_seed(0)
net = nn.Sequential(nn.Linear(xf.shape[1], 64), nn.ReLU(), nn.Linear(64, 64), nn.ReLU(), nn.Linear(64, 1))
opt = torch.optim.Adam(net.parameters(), lr=1e-3, weight_decay=1e-4)
X, Y = torch.as_tensor(xf), torch.as_tensor(yf)
rng = np.random.default_rng(0)
for _ in range(100):
    for b in np.array_split(rng.permutation(len(X)), max(1, len(X) // 64)):
        loss = nn.functional.binary_cross_entropy_with_logits(net(X[b]).squeeze(-1), Y[b])
        opt.zero_grad()
        loss.backward()
        opt.step()
with torch.no_grad():
    test_score = net(torch.as_tensor(xt)).squeeze(-1).numpy()
    fit_score = net(X).squeeze(-1).numpy()
states = mask_t.any(1)
some = (y_full & mask_t)[states].any(1)
every = ((y_full | ~mask_t)[states]).all(1)
print(json.dumps({"fit_candidates": int(len(yf)), "fit_flip_share": round(float(yf.mean()), 3),
                  "test_candidates": int(len(yt)), "test_flip_share": round(float(yt.mean()), 3),
                  "auc_fit": round(auc(fit_score, yf), 3), "auc_test": round(auc(test_score, yt), 3),
                  "test_states": int(states.sum()), "states_some_flip": int(some.sum()), "states_all_flip": int(every.sum())}))

# How often the shipped ranker's pick flips where some candidate does, against the classifier's most likely flip
if len(sys.argv) > 3:
    members = rerank.load_rankers(sys.argv[3])
    labels = rerank.load_labels(sys.argv[2].split(","))
    valid = labels["cand_valid"].astype(bool)
    feats = rerank.candidate_features(labels["object_points"], labels["goal_flow"], labels["cand_point"],
                                      labels["cand_motion"], labels["cand_leg"], motion_scale_m=labels["motion_scale_m"])
    with torch.no_grad():
        predicted = np.stack([np.where(valid, r(torch.as_tensor(feats)).numpy(), -1e6) for r in members])
        p_flip = np.where(valid, net(torch.as_tensor(feats)).squeeze(-1).numpy(), -1e6)
    pick = rerank.cautious_pick(predicted, caution=0.0)
    rows = np.flatnonzero(mask_t.any(1) & (y_full & mask_t).any(1))
    flow = np.where(valid, labels["cand_flow"], np.inf)
    print(json.dumps({"states_some_flip": int(len(rows)),
                      "ranker_pick_flips": int(y_full[rows, pick[rows]].sum()),
                      "own_pick_flips": int(y_full[rows, 0].sum()),
                      "classifier_top_flips": int(y_full[rows, p_flip[rows].argmax(1)].sum())}))
    # Two-stage: in unflipped states act only among the candidates the classifier thinks flip (p > THRESHOLD; its
    # most likely one where none is), ranked by the ranker's mean; elsewhere the ranker as shipped
    score = flow + 0.10 * rerank._unflipped(labels["cand_tilt"], valid)
    best = score.min(1)
    unflipped_state = labels["tilt_before"] >= 45
    mean = predicted.mean(0)
    for threshold in (0.3, 0.5, 0.7, 0.9):
        p = 1 / (1 + np.exp(-p_flip))
        allowed = valid & (p > threshold)
        allowed[np.arange(len(p)), p.argmax(1)] = True
        gated = np.where(allowed, mean, -1e9).argmax(1)
        two = np.where(unflipped_state, gated, pick)
        u = unflipped_state
        print(json.dumps({"threshold": threshold,
                          "unflipped_regret_cm": round(float(100 * (score[u, two[u]] - best[u]).mean()), 2),
                          "ranker_unflipped_regret_cm": round(float(100 * (score[u, pick[u]] - best[u]).mean()), 2),
                          "flips_where_some_do": int(y_full[rows, two[rows]].sum())}))
