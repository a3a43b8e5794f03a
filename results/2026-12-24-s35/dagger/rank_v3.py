"""The candidate ranker, round 2: s34 rank_features.py's MLP with more geometry, validated on held-out objects.

Features per candidate: s34's (contact relative to the cloud's centroid and lowest point, push, goal flow at the
contact and on average, extents, push/flow angle, leg, slot) plus the push's lever arm about the centroid (signed,
xy), the goal's planar motion fitted to the flow (yaw, translation), whether the push turns the object the way the
goal does (lever x yaw), the push along the goal translation, the contact's height as a fraction of the object's,
and the mean flow norm. Validation holds out whole objects (a sixth of the base names, squashed variants with their
object), which is what eval asks of it (held-out objects), as well as reporting the episode-held-out figure.
GATE_CM: at acting time the ranker overrides the policy's pick only where it predicts at least this much more
progress (cm); the regret is reported for a few gates.

  [LOSS=list|mse] [WIDTH=64] [WIN_BONUS_CM=0] [DEAD_END_CM=0] python rank_v3.py OUT.pt EPOCHS PREFIX ...   (PREFIX.npz and PREFIX.jsonl)
"""

import json
import os
import sys
import pathlib

import numpy as np
import torch
from torch import nn

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "2026-12-24-s34" / "oracle"))
from rank_features import candidate_features as features_v2  # noqa: E402

PROGRESS_SCALE_M = 0.05
SUCCESS_MEAN_FLOW_M = 0.03  # legmanip's success: mean flow below this
WIN_BONUS_M = float(os.environ.get("WIN_BONUS_CM", "0")) / 100  # added to a winning candidate's target
DEAD_END_M = float(os.environ.get("DEAD_END_CM", "0")) / 100  # taken off one that leaves nothing reachable
GATES_CM = (0.0, 0.5, 1.0, 2.0)


def planar_motion(points, flow):
    """(S, N, 3) points and goal flow -> (S,) yaw (rad) and (S, 2) translation (m) of the best planar rigid fit."""
    a = points[..., :2] - points[..., :2].mean(axis=1, keepdims=True)
    target = points[..., :2] + flow[..., :2]
    b = target - target.mean(axis=1, keepdims=True)
    cross = (a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]).sum(1)
    dot = (a * b).sum(-1).sum(1)
    yaw = np.arctan2(cross, dot)
    return yaw, flow[..., :2].mean(axis=1)


def candidate_features(object_points, goal_flow, cand_point, cand_motion, cand_leg, motion_scale_m=0.12):
    """(S, N, 3) clouds and flows, (S, K) contacts, (S, K, 3) motions in [-1, 1], (S, K) legs -> (S, K, F)."""
    base = features_v2(object_points, goal_flow, cand_point, cand_motion, cand_leg, motion_scale_m)
    s, k = cand_point.shape
    rows = np.arange(s)[:, None]
    centroid = object_points.mean(axis=1)[:, None]
    contact = object_points[rows, cand_point]
    low, high = object_points[:, :, 2].min(axis=1)[:, None], object_points[:, :, 2].max(axis=1)[:, None]
    push_xy = cand_motion[..., :2] * motion_scale_m
    direction = push_xy / (np.linalg.norm(push_xy, axis=-1, keepdims=True) + 1e-6)
    arm = contact[..., :2] - centroid[..., :2]
    lever = arm[..., 0] * direction[..., 1] - arm[..., 1] * direction[..., 0]  # > 0 turns it anticlockwise
    yaw, shift = planar_motion(object_points, goal_flow)
    along = (direction * shift[:, None]).sum(-1)
    height = (contact[..., 2] - low) / (high - low + 1e-6)
    flow_norm = np.linalg.norm(goal_flow, axis=-1).mean(axis=1)
    extra = [lever, np.broadcast_to(yaw[:, None], (s, k)) * 0.1, lever * yaw[:, None],
             along, height * 0.1, np.broadcast_to(flow_norm[:, None], (s, k))]
    return np.concatenate([base, np.stack(extra, axis=-1).astype(np.float32) * 10.0], axis=-1)


def load(prefixes):
    """Returns the stacked npz arrays and each row's base object name."""
    parts = []
    for j, prefix in enumerate(prefixes):
        part = dict(np.load(prefix + ".npz"))
        names = [json.loads(line)["object"].split(" (")[0] for line in open(prefix + ".jsonl")
                 if len(json.loads(line)["candidates_flow_cm"]) > 1][:len(part["episode"])]
        if len(names) != len(part["episode"]):
            raise ValueError(f"{prefix}: {len(names)} labelled steps in the jsonl, {len(part['episode'])} in the npz")
        part["group"] = j * 100_000 + part["episode"]
        part["object"] = np.array(names)
        part.setdefault("cand_next_options", np.full(part["cand_valid"].shape, -1))  # not recorded before s35
        parts.append(part)
    return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}


def make_model(n_features, width):
    return nn.Sequential(nn.Linear(n_features, width), nn.ReLU(), nn.Linear(width, width), nn.ReLU(),
                         nn.Linear(width, 1))


def fit(x, y, valid, rows, epochs, listwise, width, seed=0):
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    model = make_model(x.shape[-1], width)
    optimiser = torch.optim.Adam(model.parameters(), lr=1e-3, weight_decay=1e-4)
    temperature = 0.01 / PROGRESS_SCALE_M
    for _ in range(epochs):
        order = rng.permutation(rows)
        for i in range(0, len(order), 32):
            batch = order[i:i + 32]
            pred, mask = model(x[batch]).squeeze(-1), valid[batch]
            if listwise:
                logits = torch.where(mask, pred / temperature, torch.full_like(pred, -1e9))
                goal = torch.softmax(torch.where(mask, y[batch] / temperature, torch.full_like(pred, -1e9)), 1)
                loss = -(goal * torch.log_softmax(logits, dim=1)).sum(1).mean()
            else:
                loss = ((pred - y[batch])[mask] ** 2).mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
    return model


def regrets(model, x, progress, valid, rows, wins):
    """Mean one-step regret (cm) of the policy's pick and of the ranker at each gate, over `rows`, and where some
    candidate wins, how often the pick wins."""
    with torch.no_grad():
        pred = model(x[rows]).squeeze(-1).numpy()
    prog = np.where(valid[rows], progress[rows], -np.inf)
    best = prog.max(axis=1)
    pred = np.where(valid[rows], pred, -np.inf)
    chosen = pred.argmax(axis=1)
    out = {"own": 5 * float(np.mean(best - prog[:, 0]))}
    winnable = wins[rows].any(axis=1)
    out["own_wins"] = float(wins[rows][winnable, 0].mean())
    for gate in GATES_CM:
        override = pred[np.arange(len(rows)), chosen] - pred[:, 0] >= gate / 5
        pick = np.where(override, chosen, 0)
        out[f"gate{gate}"] = 5 * float(np.mean(best - prog[np.arange(len(rows)), pick]))
        out[f"gate{gate}_wins"] = float(wins[rows][np.arange(len(rows)), pick][winnable].mean())
    return {key: round(value, 3) for key, value in out.items()}


def main():
    out, epochs, prefixes = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    listwise = os.environ.get("LOSS", "list") == "list"
    width = int(os.environ.get("WIDTH", "64"))
    data = load(prefixes)
    x = torch.as_tensor(candidate_features(data["object_points"], data["goal_flow"], data["cand_point"],
                                           data["cand_motion"], data["cand_leg"]))
    progress = np.nan_to_num((data["flow_before"][:, None] - data["cand_flow"]) / PROGRESS_SCALE_M)
    valid = data["cand_valid"]
    wins = valid & (np.nan_to_num(data["cand_flow"], nan=1.0) < SUCCESS_MEAN_FLOW_M)
    # The target: one-step progress, a bonus for a win, a cost for a dead end (where the data says)
    target = progress + wins * WIN_BONUS_M / PROGRESS_SCALE_M
    if "cand_next_options" in data:
        target = target - (data["cand_next_options"] == 1) * DEAD_END_M / PROGRESS_SCALE_M
    y = torch.as_tensor(target, dtype=torch.float32)
    objects = np.unique(data["object"])
    print(f"{len(valid)} states, {len(objects)} objects, {x.shape[-1]} features", flush=True)
    # Held-out objects: three folds of a sixth of the objects each
    rng = np.random.default_rng(0)
    for fold in range(3):
        held = set(rng.choice(objects, size=max(1, len(objects) // 6), replace=False).tolist())
        val = np.flatnonzero([o in held for o in data["object"]])
        rows = np.flatnonzero([o not in held for o in data["object"]])
        model = fit(x, y, torch.as_tensor(valid), rows, epochs, listwise, width)
        print(json.dumps({"fold": fold, "held_objects": sorted(held), "states_held": len(val),
                          "fit": regrets(model, x, progress, valid, rows, wins),
                          "held": regrets(model, x, progress, valid, val, wins)}), flush=True)
    model = fit(x, y, torch.as_tensor(valid), np.arange(len(valid)), epochs, listwise, width)
    print(json.dumps({"all": regrets(model, x, progress, valid, np.arange(len(valid)), wins)}), flush=True)
    torch.save({"model": model.state_dict(), "n_features": x.shape[-1], "width": width, "features": "v3",
                "win_bonus_m": WIN_BONUS_M, "dead_end_m": DEAD_END_M, "data": prefixes}, out)


if __name__ == "__main__":
    main()
