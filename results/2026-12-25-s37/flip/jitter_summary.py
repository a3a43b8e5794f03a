"""Summarises jitter_outcomes.py's lines: how often a candidate's flip (goal tilt under 45 deg) is the same in every
run, the spread of its flow (+10 cm while unflipped) over its runs against the spread between the candidates of a
state, and how often the state's best candidate as proposed stays best on average over the jittered runs.

Usage: python jitter_summary.py FILE.jsonl ...
"""
import json
import sys
from collections import defaultdict

import numpy as np

rows = [json.loads(line) for path in sys.argv[1:] for line in open(path)]
states = defaultdict(list)
for r in rows:
    states[(r["seed"], r["episode"])].append(r)
same_flip, within, between, best_kept, regret_of_nominal_best = 0, [], [], 0, []
for cands in states.values():
    scores = []
    for c in cands:
        runs = [run for run in c["runs"] if not run["unreachable"] and not run["fell"]]
        if len(runs) < 2:
            continue
        flips = [run["tilt_deg"] < 45 for run in runs]
        same_flip += all(flips) or not any(flips)
        score = np.array([run["flow_cm"] + 10.0 * (run["tilt_deg"] >= 45) for run in runs])
        within.append(score.std())
        scores.append((score[0], score[1:].mean()))
    if len(scores) >= 2:
        nominal, jittered = np.array(scores).T
        between.append(nominal.std())
        best_kept += int(nominal.argmin() == jittered.argmin())
        regret_of_nominal_best.append(jittered[nominal.argmin()] - jittered.min())
print(json.dumps({"states": len(states), "candidates": len(within),
                  "flip_the_same_in_every_run": round(same_flip / len(within), 3),
                  "within_candidate_spread_cm_median": round(float(np.median(within)), 2),
                  "within_candidate_spread_cm_mean": round(float(np.mean(within)), 2),
                  "between_candidates_spread_cm_median": round(float(np.median(between)), 2),
                  "nominal_best_is_jittered_best": f"{best_kept} of {len(between)}",
                  "jittered_regret_of_nominal_best_cm_mean": round(float(np.mean(regret_of_nominal_best)), 2)}))
