"""Probe: does a ranker fitted on multi-push-fixed labels alone rank multi-push-fixed's held-out objects better than
one fitted on every multi file (the shipped recipe)?  Held-out-object folds over all files; each ensemble (5 members,
defaults) is scored on the held objects' multi-push-fixed states only, at cautions 0 and 1.

Usage: python task_folds.py FOLDS MPF.npz,... OTHER.npz,... > one JSON line per fold and arm
"""
import json
import sys


from legmanip import rerank

folds = int(sys.argv[1])
mpf, other = sys.argv[2].split(","), sys.argv[3].split(",")
labels = rerank.load_labels(mpf + other)
file_of = labels["episode"] // 1_000_000
is_mpf = file_of < len(mpf)
for j, (fit_rows, held_rows, _held) in enumerate(rerank.held_out_object_folds(labels["object"], folds, seed=1)):
    held_mpf = held_rows[is_mpf[held_rows]]
    arms = {"all_files": fit_rows, "mpf_only": fit_rows[is_mpf[fit_rows]]}
    for arm, rows in arms.items():
        members = [rerank.fit_ranker(labels, seed=m, rows=rows) for m in range(5)]
        for caution in (0.0, 1.0):
            print(json.dumps({"fold": j, "arm": arm, "fit_states": int(len(rows)), "caution": caution}
                             | rerank.ranking_report(members, labels, held_mpf, caution=caution)), flush=True)
