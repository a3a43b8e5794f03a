"""Probe: does fitting to the mean over jittered runs (fit --robust) pick better pushes than fitting to the nominal
outcome, judged on held-out robust labels by each candidate's mean outcome over its nominal and jittered runs?

Each robust file is held out in turn (its episodes never seen in the fit); the fit sees the plain files (rounds 0-2,
their nominal outcome standing for all runs, so that the robust mean is the nominal there) and the other robust
files. Arms: the shipped ranker; plain fit (nominal targets everywhere); robust fit (mean over runs where a file has
them); robust fit on the robust files only. Prints one JSON line per arm and held-out file.

Usage: python robust_probe.py MEMBERS "PLAIN.npz,..." "ROBUST.npz,..."
"""
import json
import sys

import numpy as np
import torch

from legmanip import rerank

FLIP_PENALTY_M = 0.10
SHIPPED = "integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt"


def with_runs(labels, runs):
    """Returns `labels` with jittered runs; where it has none, the nominal outcome repeated `runs` times."""
    if "cand_jitter_flow" in labels:
        return labels
    return dict(labels, cand_jitter_flow=np.repeat(labels["cand_flow"][..., None], runs, axis=2),
                cand_jitter_tilt=np.repeat(labels["cand_tilt"][..., None], runs, axis=2))


def stack(parts):
    keys = set.intersection(*(set(p) for p in parts)) - {"motion_scale_m"}
    out = {k: np.concatenate([p[k] for p in parts]) for k in keys}
    return out | {"motion_scale_m": parts[0]["motion_scale_m"]}


def mean_score(labels):
    """Returns (states, width): each candidate's flow + flip penalty while unflipped, averaged over its runs."""
    valid = labels["cand_valid"].astype(bool)
    runs = [(labels["cand_flow"], labels["cand_tilt"])] + [
        (labels["cand_jitter_flow"][..., r], labels["cand_jitter_tilt"][..., r])
        for r in range(labels["cand_jitter_flow"].shape[2])]
    scores = [np.where(valid, f, np.inf) + FLIP_PENALTY_M * rerank._unflipped(t, valid) for f, t in runs]
    return np.mean(scores, axis=0), np.mean([np.where(valid, f, np.inf) < 0.03 for f, _ in runs], axis=0)


def judge(members, labels):
    valid = labels["cand_valid"].astype(bool)
    score, win_share = mean_score(labels)
    features = torch.as_tensor(rerank.candidate_features(
        labels["object_points"], labels["goal_flow"], labels["cand_point"], labels["cand_motion"],
        labels["cand_leg"], motion_scale_m=labels["motion_scale_m"]))
    with torch.no_grad():
        predicted = np.stack([np.where(valid, m(features).numpy(), -1e6) for m in members])
    pick = rerank.cautious_pick(predicted, caution=0.0)
    rows = np.arange(len(pick))
    unflipped = labels["tilt_before"] >= 45
    regret = 100 * (score[rows, pick] - score.min(1))
    return {"states": int(len(rows)), "regret_cm": round(float(regret.mean()), 3),
            "regret_unflipped_cm": round(float(regret[unflipped].mean()), 3),
            "regret_flipped_cm": round(float(regret[~unflipped].mean()), 3),
            "own_pick_regret_cm": round(float((100 * (score[:, 0] - score.min(1))).mean()), 3),
            "mean_win_share_picked": round(float(win_share[rows, pick].mean()), 3)}


def main():
    n_members = int(sys.argv[1])
    plain_paths = sys.argv[2].split(",")
    robust_paths = sys.argv[3].split(",")
    plain = rerank.load_labels(plain_paths)
    robust = [rerank.load_labels([p]) for p in robust_paths]
    runs = robust[0]["cand_jitter_flow"].shape[2]
    shipped = rerank.load_rankers(SHIPPED)
    for held, held_path in enumerate(robust_paths):
        others = [r for j, r in enumerate(robust) if j != held]
        test = robust[held]
        arms = {"shipped": shipped}
        fits = {"plain": (stack([plain] + [{k: v for k, v in o.items() if not k.startswith("cand_jitter")}
                                           for o in others]), False),
                "robust": (stack([with_runs(plain, runs)] + others), True),
                "robust_only": (stack(others), True)}
        for name, (labels, robust_fit) in fits.items():
            if not len(labels["cand_valid"]):
                continue
            arms[name] = [rerank.fit_ranker(labels, flip_penalty_m=FLIP_PENALTY_M, robust=robust_fit, seed=s)
                          for s in range(n_members)]
        for name, members in arms.items():
            print(json.dumps({"held_out": held_path.rsplit("/", 1)[-1], "arm": name} | judge(members, test)),
                  flush=True)


if __name__ == "__main__":
    main()
