"""Pairs the 10-member ensemble's PyBullet runs (r1r2_seed*.json) with sessions 36-37's PyBullet runs of the shipped
flip ranker and of the flip policy alone on the same seeds; prints the splits and exact McNemar p.

Usage: python pair.py SEED [SEED ...]
"""
import sys
from pathlib import Path

sys.path.insert(0, "tools")
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

HERE = "results/2026-12-26-s38/flip/pybullet"


def earlier(arm, seed):
    folder = "results/2026-12-24-s36/flip/pybullet" if seed < 2 else "results/2026-12-25-s37/flip/pybullet"
    return f"{folder}/{arm}_seed{seed}.json"


seeds = [int(s) for s in sys.argv[1:]]
for arm in ("rerank", "bundled"):
    totals = [0, 0, 0, 0]
    for seed in seeds:
        base, new = Path(earlier(arm, seed)), Path(f"{HERE}/r1r2_seed{seed}.json")
        a, b = (sum(e["success"] for e in load(path)["per_episode"]) for path in (base, new))
        only_base, only_new = (len(won) for won in paired(base, new))
        totals = [totals[0] + a, totals[1] + b, totals[2] + only_base, totals[3] + only_new]
        print(f"seed {seed}: {arm} {a}, r1r2 {b}")
    print(f"seeds {seeds}: {arm} {totals[0]}, r1r2 {totals[1]} of {40 * len(seeds)}; only {arm} {totals[2]}, only "
          f"r1r2 {totals[3]}, McNemar p = {mcnemar_p(totals[2], totals[3]):.2g}")
