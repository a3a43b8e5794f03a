"""Probe: rankers fitted per phase (states whose box is not yet flipped, and the rest) against one fitted on all
states (the shipped recipe), all on rounds 0-1 (five members, flip penalty 0.10), scored at caution 0 on round 2's
states (those the shipped ranker visits). Prints one JSON line per arm and phase.

Usage: python phase_rankers.py FIT.npz,... TEST.npz,...
"""
import json
import sys

import numpy as np

from legmanip import rerank

fit = rerank.load_labels(sys.argv[1].split(","))
test = rerank.load_labels(sys.argv[2].split(","))
fit_unflipped = fit["tilt_before"] >= 45
test_unflipped = test["tilt_before"] >= 45
arms = {"all states": np.arange(len(fit_unflipped)), "unflipped only": np.flatnonzero(fit_unflipped),
        "flipped only": np.flatnonzero(~fit_unflipped)}
for arm, rows in arms.items():
    members = [rerank.fit_ranker(fit, flip_penalty_m=0.10, seed=m, rows=rows) for m in range(5)]
    for phase, mask in (("unflipped", test_unflipped), ("flipped", ~test_unflipped)):
        print(json.dumps({"arm": arm, "fit_states": int(len(rows)), "phase": phase} | rerank.ranking_report(
            members, test, np.flatnonzero(mask), caution=0.0, flip_penalty_m=0.10)), flush=True)
