"""Probe: does a ranker that sees the cloud around each candidate's contact rank the flip better than the 26-feature
MLP? Both fitted listwise to the same targets (legmanip.rerank._targets: progress in flow + 10 cm while unflipped,
10 cm win bonus) on rounds 0-1, scored at caution 0 (members' mean) on round 2's states, by phase.

The cloud ranker: 64 cloud points (a fixed random subset per state) relative to the contact, with their goal flows
and the push, through a shared per-point MLP and a max-pool, joined to the 26 features, then an MLP to a score.

Usage: python cloud_ranker.py MEMBERS FIT.npz,... TEST.npz,...
"""
import json
import sys

import numpy as np
import torch
from torch import nn

from legmanip import rerank

N_POINTS = int(__import__("os").environ.get("N_POINTS", 64))


class CloudRanker(nn.Module):
    def __init__(self, width=64):
        super().__init__()
        self.point = nn.Sequential(nn.Linear(9, width), nn.ReLU(), nn.Linear(width, width), nn.ReLU())
        self.head = nn.Sequential(nn.Linear(width + rerank.N_FEATURES, width), nn.ReLU(), nn.Linear(width, width),
                                  nn.ReLU(), nn.Linear(width, 1))

    def forward(self, cloud, features):  # (B, K, P, 9), (B, K, F) -> (B, K)
        pooled = self.point(cloud).max(dim=2).values
        return self.head(torch.cat([pooled, features], dim=-1)).squeeze(-1)


def inputs(labels, seed=0):
    rng = np.random.default_rng(seed)
    s, n = labels["object_points"].shape[:2]
    subset = np.stack([rng.choice(n, N_POINTS, replace=False) for _ in range(s)])
    rows = np.arange(s)[:, None]
    points = labels["object_points"][rows, subset]  # (S, P, 3)
    flow = labels["goal_flow"][rows, subset]
    contact = labels["object_points"][rows, labels["cand_point"]]  # (S, K, 3)
    push = labels["cand_motion"] * labels["motion_scale_m"]  # (S, K, 3)
    k = contact.shape[1]
    relative = points[:, None] - contact[:, :, None]  # (S, K, P, 3)
    cloud = np.concatenate([relative, np.broadcast_to(flow[:, None], relative.shape),
                            np.broadcast_to(push[:, :, None], relative.shape)], axis=-1) * rerank.FEATURE_SCALE
    features = rerank.candidate_features(labels["object_points"], labels["goal_flow"], labels["cand_point"],
                                         labels["cand_motion"], labels["cand_leg"],
                                         motion_scale_m=labels["motion_scale_m"])
    assert cloud.shape == (s, k, N_POINTS, 9)
    return torch.as_tensor(cloud.astype(np.float32)), torch.as_tensor(features)


def fit(model, cloud, features, labels, seed, epochs=60):
    target, valid = rerank._targets(labels, 0.10, 0.03, 0.0, 0.10)
    y, mask = torch.as_tensor(target, dtype=torch.float32), torch.as_tensor(valid)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3, weight_decay=1e-4)
    temperature = rerank.LIST_TEMPERATURE_M / rerank.PROGRESS_SCALE_M
    never = torch.tensor(-1e9)
    for _ in range(epochs):
        order = rng.permutation(len(valid))
        for start in range(0, len(order), 32):
            b = order[start:start + 32]
            logits = torch.where(mask[b], model(cloud[b], features[b]) / temperature, never)
            goal = torch.softmax(torch.where(mask[b], y[b] / temperature, never), dim=1)
            loss = -(goal * torch.log_softmax(logits, dim=1)).sum(1).mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
    return model.eval()


def regret_by_phase(predicted, labels):
    valid = labels["cand_valid"].astype(bool)
    flow = np.where(valid, labels["cand_flow"], np.inf)
    score = flow + 0.10 * rerank._unflipped(labels["cand_tilt"], valid)
    pick = np.where(valid, predicted, -1e9).argmax(1)
    regret = 100 * (score[np.arange(len(pick)), pick] - score.min(1))
    unflipped = labels["tilt_before"] >= 45
    wins = flow < 0.03
    out = {}
    for phase, m in (("unflipped", unflipped), ("flipped", ~unflipped)):
        out[phase] = {"regret_cm": round(float(regret[m].mean()), 3),
                      "wins_picked": int(wins[m][np.arange(m.sum()), pick[m]].sum()),
                      "wins_offered": int(wins[m].any(1).sum())}
    return out


if __name__ == "__main__":
    members = int(sys.argv[1])
    fit_labels = rerank.load_labels(sys.argv[2].split(","))
    test_labels = rerank.load_labels(sys.argv[3].split(","))
    cloud_fit, feat_fit = inputs(fit_labels)
    cloud_test, feat_test = inputs(test_labels, seed=1)
    for arm in ("mlp26", "cloud"):
        scores = []
        for m in range(members):
            if arm == "mlp26":
                ranker = rerank.fit_ranker(fit_labels, flip_penalty_m=0.10, seed=m)
                with torch.no_grad():
                    scores.append(ranker(feat_test).numpy())
            else:
                model = fit(CloudRanker(), cloud_fit, feat_fit, fit_labels, seed=m)
                with torch.no_grad():
                    scores.append(model(cloud_test, feat_test).numpy())
            print(json.dumps({"arm": arm, "members": m + 1} | regret_by_phase(np.mean(scores, axis=0), test_labels)),
                  flush=True)
