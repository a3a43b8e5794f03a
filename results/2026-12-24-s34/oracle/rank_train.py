"""Learns to rank the policy's candidates by what they do: a copy of the bundled critic, its first head regressed on
each candidate's true one-step progress (flow before minus flow after, from lookahead.py's DUMP=1 files, training
objects only). Reports, on episodes held out of the fit, how much progress is lost against the best candidate
(regret) when choosing by the policy's own pick and when choosing by the ranker.

  [FREEZE=1] [LOSS=mse|list] [LR=1e-4] python results/2026-12-24-s34/oracle/rank_train.py OUT.pt EPOCHS DATA.npz ...
FREEZE=1 trains the first head alone on the bundled critic's point features; LOSS=list fits each state's softmax
over its candidates (temperature 1 cm of progress) instead of each candidate's progress.
"""

import json
import os
import sys
import time

import numpy as np
import torch

import pcpolicy
from legmanip.evaluate import bundled_checkpoint
from pcpolicy.maps import observation_indices, observation_to_tensors, prepare_inputs

PROGRESS_SCALE_M = 0.05  # targets in units of 5 cm of progress


def load(paths):
    parts = [dict(np.load(p)) for p in paths]
    for j, part in enumerate(parts):
        part["group"] = np.full(len(part["episode"]), j) * 100_000 + part["episode"]
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def batch_predictions(critic, config, data, rows):
    obs = {key: data[key][rows] for key in ("object_points", "background_points", "goal_flow")}
    tensors = observation_to_tensors(obs)
    indices = observation_indices(tensors, config.network)
    inputs = prepare_inputs(tensors, config.network.flow_scale)
    points = torch.as_tensor(data["cand_point"][rows], dtype=torch.long)
    features = critic.point_features(inputs, indices, targets=points)  # (B, K, F)
    b, k, f = features.shape
    motion = torch.as_tensor(data["cand_motion"][rows]).reshape(b * k, 3)
    leg = torch.as_tensor(data["cand_leg"][rows], dtype=torch.long).reshape(b * k)
    return critic.q_at(features.reshape(b * k, f), motion, leg)[0].reshape(b, k)


def regret(pred, data, rows):
    """Mean progress lost against each state's best candidate (cm): by the policy's pick and by `pred`."""
    progress = data["flow_before"][rows, None] - data["cand_flow"][rows]
    valid = data["cand_valid"][rows]
    progress = np.where(valid, progress, -np.inf)
    best = progress.max(axis=1)
    chosen = np.where(valid, pred, -np.inf).argmax(axis=1)
    return (100 * float(np.mean(best - progress[:, 0])),
            100 * float(np.mean(best - progress[np.arange(len(rows)), chosen])),
            float(np.mean(chosen == progress.argmax(axis=1))), float(np.mean(progress.argmax(axis=1) == 0)))


def main():
    out, epochs, paths = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
    torch.manual_seed(0)
    torch.set_num_threads(int(torch.get_num_threads()))
    data = load(paths)
    groups = np.unique(data["group"])
    rng = np.random.default_rng(0)
    held = set(rng.choice(groups, size=max(1, len(groups) // 6), replace=False).tolist())
    val = np.flatnonzero([g in held for g in data["group"]])
    fit = np.flatnonzero([g not in held for g in data["group"]])
    print(f"{len(data['episode'])} states ({len(fit)} fit, {len(val)} held out), {len(groups)} episodes", flush=True)
    policy = pcpolicy.Policy.from_checkpoint(bundled_checkpoint("multi-push-random", "ours"))
    critic, config = policy.critic.train(), policy.config
    if os.environ.get("FREEZE") == "1":
        for parameter in critic.backbone.parameters():
            parameter.requires_grad_(False)
    trained = [parameter for parameter in critic.parameters() if parameter.requires_grad]
    optimiser = torch.optim.Adam(trained, lr=float(os.environ.get("LR", "1e-4")))
    listwise = os.environ.get("LOSS", "mse") == "list"
    progress = (data["flow_before"][:, None] - data["cand_flow"]) / PROGRESS_SCALE_M
    target_all = torch.as_tensor(np.nan_to_num(progress), dtype=torch.float32)
    valid_all = torch.as_tensor(data["cand_valid"])

    def evaluate():
        critic.eval()
        with torch.no_grad():
            preds = np.concatenate([batch_predictions(critic, config, data, val[i:i + 64]).numpy()
                                    for i in range(0, len(val), 64)])
        critic.train()
        return regret(preds, data, val)

    own, ranked, agree, own_best = evaluate()
    log = [{"epoch": 0, "regret_own_cm": own, "regret_ranker_cm": ranked, "ranker_picks_best": agree,
            "own_pick_best": own_best}]
    print(json.dumps(log[-1]), flush=True)
    started = time.perf_counter()
    for epoch in range(1, epochs + 1):
        order = rng.permutation(fit)
        losses = []
        for i in range(0, len(order), 32):
            rows = order[i:i + 32]
            pred = batch_predictions(critic, config, data, rows)
            mask = valid_all[rows]
            if listwise:
                temperature = 0.01 / PROGRESS_SCALE_M
                logits = torch.where(mask, pred / temperature, torch.full_like(pred, -1e9))
                goal = torch.softmax(torch.where(mask, target_all[rows] / temperature,
                                                 torch.full_like(pred, -1e9)), dim=1)
                loss = -(goal * torch.log_softmax(logits, dim=1)).sum(dim=1).mean()
            else:
                loss = ((pred - target_all[rows])[mask] ** 2).mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            losses.append(float(loss.detach()))
        own, ranked, agree, own_best = evaluate()
        log.append({"epoch": epoch, "loss": float(np.mean(losses)), "regret_own_cm": own, "regret_ranker_cm": ranked,
                    "ranker_picks_best": agree, "own_pick_best": own_best,
                    "wall_s": round(time.perf_counter() - started, 1)})
        print(json.dumps(log[-1]), flush=True)
        torch.save({"critic": critic.state_dict(), "log": log, "data": paths}, out)


if __name__ == "__main__":
    main()
