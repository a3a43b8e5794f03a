"""Probe: the flip ranker's held-out-box folds (caution 0, flip penalty 0.10, 5 members) at other fit settings.

Usage: python capacity_folds.py WIDTH EPOCHS WIN_BONUS LABELS.npz ... > one JSON line per fold
"""
import json
import sys

from legmanip import rerank

width, epochs, win_bonus = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
labels = rerank.load_labels(sys.argv[4:])
for j, (fit_rows, held_rows, _) in enumerate(rerank.held_out_object_folds(labels["object"], 3)):
    members = [rerank.fit_ranker(labels, epochs=epochs, win_bonus_m=win_bonus, flip_penalty_m=0.10, width=width,
                                 seed=m, rows=fit_rows) for m in range(5)]
    print(json.dumps({"width": width, "epochs": epochs, "win_bonus_m": win_bonus, "fold": j}
                     | rerank.ranking_report(members, labels, held_rows, caution=0.0, flip_penalty_m=0.10)), flush=True)
