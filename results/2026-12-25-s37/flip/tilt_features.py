"""Probe: do goal-tilt features (from a 3-D rigid fit of the goal flow) help the flip ranker offline?

Compares legmanip.rerank's held-out-box folds (flip penalty 0.10, 5 members) with the 26 features and with 5 more:
the goal's tilt of the up axis (rad), where the up axis goes in xy, the push's alignment with that and that times
the contact's height fraction.  Usage: python tilt_features.py LABELS.npz ... > tilt_features.jsonl
"""
import json
import sys

import numpy as np

from legmanip import rerank

BASE = rerank.candidate_features
EXTRA = 5


def goal_up(points, flow):
    """(S, 3) where the object's current up axis goes at the goal (Kabsch fit of points -> points + flow)."""
    a = points - points.mean(axis=1, keepdims=True)
    moved = points + flow
    b = moved - moved.mean(axis=1, keepdims=True)
    h = np.einsum("sni,snj->sij", a, b)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(np.einsum("sij,sjk->sik", u, vt)))
    fix = np.ones((len(points), 3))
    fix[:, 2] = d
    rot = np.einsum("sji,sj,skj->sik", vt, fix, u)  # R = V diag(1,1,d) U^T
    return rot[:, :, 2]


def with_tilt(object_points, goal_flow, point_index, motion, leg_index, *, motion_scale_m):
    base = BASE(object_points, goal_flow, point_index, motion, leg_index, motion_scale_m=motion_scale_m)
    s, k = point_index.shape
    up = goal_up(object_points.astype(np.float64), goal_flow.astype(np.float64))
    tilt = np.arccos(np.clip(up[:, 2], -1, 1))
    push = motion[..., :2] / (np.linalg.norm(motion[..., :2], axis=-1, keepdims=True) + 1e-6)
    align = (push * up[:, None, :2]).sum(-1)
    low = object_points[:, :, 2].min(axis=1)[:, None]
    high = object_points[:, :, 2].max(axis=1)[:, None]
    contact = object_points[np.arange(s)[:, None], point_index]
    frac = (contact[..., 2] - low) / (high - low + 1e-6)
    extra = np.stack([np.broadcast_to(tilt[:, None], (s, k)), np.broadcast_to(up[:, None, 0], (s, k)),
                      np.broadcast_to(up[:, None, 1], (s, k)), align, align * frac], axis=-1)
    return np.concatenate([base, extra.astype(np.float32)], axis=-1)


def folds(labels, caution):
    out = []
    for fit_rows, held_rows, _ in rerank.held_out_object_folds(labels["object"], 3):
        members = [rerank.fit_ranker(labels, flip_penalty_m=0.10, seed=m, rows=fit_rows) for m in range(5)]
        out.append(rerank.ranking_report(members, labels, held_rows, caution=caution, flip_penalty_m=0.10))
    return out


if __name__ == "__main__":
    labels = rerank.load_labels(sys.argv[1:])
    for name in ("base", "tilt"):
        if name == "tilt":
            rerank.candidate_features = with_tilt
            rerank.N_FEATURES = 26 + EXTRA
            rerank.CandidateRanker.__init__.__defaults__ = (64, 26 + EXTRA, None)
        for caution in (0.0, 1.0):
            for j, report in enumerate(folds(labels, caution)):
                print(json.dumps({"features": name, "caution": caution, "fold": j} | report), flush=True)
