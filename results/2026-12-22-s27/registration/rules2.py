"""Offline: ranking rules on the hypotheses logged by reg_visible.py (ACT=now), per observation.

Usage: python rules2.py TRACE.jsonl...
Hypothesis columns: flow, visible Chamfer, one-sided Chamfer (observed -> model), backward (model's visible
points -> observed), flow error against the truth, rotation angle (deg). "track" rules simulate a tracker
within each episode: the pick nearest (least rotation, world frame) to the rule's own previous pick.
"""

import json
import sys

import numpy as np

FLOW, VIS, FWD, BWD, ERR, ANG = range(6)


def ranks(values):
    return np.argsort(np.argsort(values, kind="stable"), kind="stable")


def angle_deg(rotation):
    return float(np.degrees(np.arccos(np.clip((np.trace(rotation[:3, :3]) - 1) / 2, -1.0, 1.0))))


def fits(h, column, rel):
    return np.flatnonzero(h[:, column] <= (1 + rel) * h[:, column].min())


def least(h, candidates, key):
    return int(candidates[np.argmin(key[candidates])])


def rule_single(column, rel):
    return lambda h, worlds, prev: least(h, fits(h, column, rel), h[:, ANG])


def rule_track(column, rel):
    def pick(h, worlds, prev):
        candidates = fits(h, column, rel)
        if prev is None:
            return least(h, candidates, h[:, ANG])
        moved = np.asarray([angle_deg(np.linalg.inv(w) @ prev) for w in worlds])
        return least(h, candidates, moved)
    return pick


def rule_ranks(weight):
    return lambda h, worlds, prev: int(np.lexsort((h[:, FWD], ranks(h[:, FLOW]) + weight * ranks(h[:, FWD])))[0])


RULES = {"ranks w=1 (now)": rule_ranks(1.0), "ranks w=24": rule_ranks(24.0)}
for name, column in (("one-sided", FWD), ("visible", VIS)):
    for rel in (0.1, 0.2, 0.4):
        RULES[f"{name} fits +{rel:.0%}, least angle"] = rule_single(column, rel)
        RULES[f"{name} fits +{rel:.0%}, track"] = rule_track(column, rel)

for path in sys.argv[1:]:
    rows = [json.loads(line) for line in open(path)]
    print(f"{path}: {len(rows)} observations, a right candidate in {np.mean([r['best_error_m'] < 0.01 for r in rows]):.0%}")
    for name, rule in RULES.items():
        errors, prev = [], None
        for r in rows:
            h, worlds = np.asarray(r["hypotheses"]), [np.asarray(w) for w in r["worlds"]]
            if r["episode_start"]:
                prev = None
            i = rule(h, worlds, prev)
            prev = worlds[i]
            errors.append(h[i, ERR])
        errors = np.asarray(errors)
        print(f"  {name:34s} right {np.mean(errors < 0.01):6.1%}  mean error {errors.mean() * 100:5.2f} cm")
