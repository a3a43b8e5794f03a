"""Offline: how often each ranking rule picks a right hypothesis (flow error < 1 cm) on logged candidates.

Usage: python rank_rules.py TRACE.jsonl...   (traces written by reg_trace.py)
"""

import json
import sys

import numpy as np


def ranks(values):
    return np.argsort(np.argsort(values, kind="stable"), kind="stable")


def paper_ranks(flow, chamfer, weight):
    score = ranks(flow) + weight * ranks(chamfer)
    return int(np.lexsort((chamfer, score))[0])


def fit_then_flow(flow, chamfer, rel, abs_m):
    fits = chamfer <= chamfer.min() * (1 + rel) + abs_m
    return int(np.flatnonzero(fits)[np.argmin(flow[fits])])


RULES = {
    "ranks w=1 (legmanip now)": lambda f, c: paper_ranks(f, c, 1.0),
    "ranks w=24 (ptreg default)": lambda f, c: paper_ranks(f, c, 24.0),
    "ranks w=4 (paper-like)": lambda f, c: paper_ranks(f, c, 4.0),
    "least Chamfer": lambda f, c: int(np.argmin(c)),
    "fit (+10 %) then least flow": lambda f, c: fit_then_flow(f, c, 0.10, 0.0),
    "fit (+20 %) then least flow": lambda f, c: fit_then_flow(f, c, 0.20, 0.0),
    "fit (+0.5 mm) then least flow": lambda f, c: fit_then_flow(f, c, 0.0, 0.0005),
    "fit (+1 mm) then least flow": lambda f, c: fit_then_flow(f, c, 0.0, 0.001),
}

for path in sys.argv[1:]:
    rows = [json.loads(line) for line in open(path)]
    print(f"{path}: {len(rows)} observations; a right candidate exists in "
          f"{sum(min(h[2] for h in r['hypotheses']) < 0.01 for r in rows)}")
    for name, rule in RULES.items():
        errors = []
        for r in rows:
            h = np.asarray(r["hypotheses"])
            errors.append(h[rule(h[:, 0], h[:, 1]), 2])
        errors = np.asarray(errors)
        print(f"  {name:32s} right {np.mean(errors < 0.01) * 100:5.1f} %  median error {np.median(errors) * 100:5.2f} cm")
