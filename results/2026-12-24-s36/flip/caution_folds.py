"""Held-out-box folds of the round-0 flip ensemble at several cautions (and without the flip penalty): one-step
regret in flow + 10 cm while unflipped, and wins where a win was on offer.

    python caution_folds.py LABELS.npz ...
"""
import json
import sys

from legmanip import rerank

labels = rerank.load_labels(sys.argv[1:])
for penalty in (0.10, 0.0):
    for fit_rows, held_rows, _ in rerank.held_out_object_folds(labels["object"], 3):
        members = [rerank.fit_ranker(labels, flip_penalty_m=penalty, seed=seed, rows=fit_rows) for seed in range(5)]
        for caution in (0.0, 0.5, 1.0):
            report = rerank.ranking_report(members, labels, held_rows, caution=caution, flip_penalty_m=0.10)
            print(json.dumps({"fit_flip_penalty_m": penalty, "caution": caution} | report), flush=True)
