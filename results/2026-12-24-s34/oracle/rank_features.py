"""A small ranker on hand-made candidate features, beside rank_train.py's critic copy: per candidate, the contact
relative to the object cloud's centroid and lowest point, the push, the goal flow at the contact and on average,
the object's extents, the angle between push and mean goal flow, the leg, and the candidate's slot (0: the policy's
pick, last: its half motion). An MLP scores each; fitted listwise (softmax over a state's candidates, 1 cm of
progress as temperature) or by MSE on progress. Held-out episodes as in rank_train.py.

  [LOSS=list|mse] python results/2026-12-24-s34/oracle/rank_features.py OUT.pt EPOCHS DATA.npz ...
"""

import json
import os
import sys

import numpy as np
import torch
from torch import nn

PROGRESS_SCALE_M = 0.05


def candidate_features(object_points, goal_flow, cand_point, cand_motion, cand_leg, motion_scale_m=0.12):
    """(S, N, 3) clouds and flows, (S, K) contacts, (S, K, 3) motions in [-1, 1], (S, K) legs -> (S, K, F)."""
    s, k = cand_point.shape
    centroid = object_points.mean(axis=1, keepdims=True)
    low = object_points[:, :, 2].min(axis=1)[:, None]
    extent = object_points.max(axis=1) - object_points.min(axis=1)
    rows = np.arange(s)[:, None]
    contact = object_points[rows, cand_point]
    flow_at = goal_flow[rows, cand_point]
    mean_flow = goal_flow.mean(axis=1, keepdims=True)
    push = cand_motion * motion_scale_m
    push_xy = push[..., :2]
    flow_xy = np.broadcast_to(mean_flow[..., :2], push_xy.shape)
    cos = (push_xy * flow_xy).sum(-1) / (np.linalg.norm(push_xy, axis=-1) * np.linalg.norm(flow_xy, axis=-1) + 1e-6)
    slot = np.broadcast_to(np.arange(k) / 6.0, (s, k))  # lookahead.py puts at most 7 candidates, the pick first
    parts = [contact - centroid, (contact[..., 2] - low)[..., None], push, np.linalg.norm(push, axis=-1)[..., None],
             flow_at, np.broadcast_to(mean_flow, (s, k, 3)), np.broadcast_to(extent[:, None], (s, k, 3)),
             cos[..., None], cand_leg[..., None].astype(float), slot[..., None]]
    return np.concatenate(parts, axis=-1).astype(np.float32) * 10.0  # about unit scale (10 cm -> 1)


def main():
    out, epochs, paths = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    listwise = os.environ.get("LOSS", "list") == "list"
    torch.manual_seed(0)
    parts = [dict(np.load(p)) for p in paths]
    for j, part in enumerate(parts):
        part["group"] = j * 100_000 + part["episode"]
    data = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    x = torch.as_tensor(candidate_features(data["object_points"], data["goal_flow"], data["cand_point"],
                                           data["cand_motion"], data["cand_leg"]))
    progress = (data["flow_before"][:, None] - data["cand_flow"]) / PROGRESS_SCALE_M
    y = torch.as_tensor(np.nan_to_num(progress), dtype=torch.float32)
    valid = torch.as_tensor(data["cand_valid"])
    groups = np.unique(data["group"])
    rng = np.random.default_rng(0)
    held = set(rng.choice(groups, size=max(1, len(groups) // 6), replace=False).tolist())
    val = np.flatnonzero([g in held for g in data["group"]])
    fit = np.flatnonzero([g not in held for g in data["group"]])
    model = nn.Sequential(nn.Linear(x.shape[-1], 64), nn.ReLU(), nn.Linear(64, 64), nn.ReLU(), nn.Linear(64, 1))
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3, weight_decay=1e-4)
    temperature = 0.01 / PROGRESS_SCALE_M

    def regret(rows):
        with torch.no_grad():
            pred = model(x[rows]).squeeze(-1).numpy()
        prog = np.where(data["cand_valid"][rows], progress[rows], -np.inf)
        best = prog.max(axis=1)
        chosen = np.where(data["cand_valid"][rows], pred, -np.inf).argmax(axis=1)
        return (5 * float(np.mean(best - prog[:, 0])), 5 * float(np.mean(best - prog[np.arange(len(rows)), chosen])))

    print(f"{len(data['episode'])} states ({len(fit)} fit, {len(val)} held out)", flush=True)
    log = []
    for epoch in range(epochs + 1):
        if epoch:
            order = rng.permutation(fit)
            for i in range(0, len(order), 32):
                rows = order[i:i + 32]
                pred, mask = model(x[rows]).squeeze(-1), valid[rows]
                if listwise:
                    logits = torch.where(mask, pred / temperature, torch.full_like(pred, -1e9))
                    goal = torch.softmax(torch.where(mask, y[rows] / temperature, torch.full_like(pred, -1e9)), 1)
                    loss = -(goal * torch.log_softmax(logits, dim=1)).sum(1).mean()
                else:
                    loss = ((pred - y[rows])[mask] ** 2).mean()
                optimiser.zero_grad()
                loss.backward()
                optimiser.step()
        own_fit, ranker_fit = regret(fit)
        own, ranker = regret(val)
        log.append({"epoch": epoch, "fit_regret_own_cm": round(own_fit, 3), "fit_regret_ranker_cm": round(ranker_fit, 3),
                    "regret_own_cm": round(own, 3), "regret_ranker_cm": round(ranker, 3)})
        if epoch % 10 == 0 or epoch == epochs:
            print(json.dumps(log[-1]), flush=True)
    torch.save({"model": model.state_dict(), "n_features": x.shape[-1], "log": log, "data": paths}, out)


if __name__ == "__main__":
    main()
