"""Pairs a flip arm's files (evals/NAME_seed*.json) with the shipped flip ranker's over the same seeds (sessions
36-37's files, the default acting path's episodes) and prints per seed and the exact McNemar p over all.

Usage: python pair_arm.py NAME [SEED ...]   (seeds 0-6 by default)
"""
import json
import sys
from pathlib import Path

sys.path.insert(0, "tools")
from summarise_screens import mcnemar_p  # noqa: E402

SHIPPED = {s: f"results/2026-12-24-s36/flip/evals/r1fp10c0_seed{s}.json" for s in range(5)} | {
    s: f"results/2026-12-25-s37/flip/evals/r1c0_seed{s}.json" for s in (5, 6)}
name = sys.argv[1]
seeds = [int(s) for s in sys.argv[2:]] or list(range(7))
totals = [0, 0, 0, 0]
for seed in seeds:
    shipped = json.loads(Path(SHIPPED[seed]).read_text())["per_episode"]
    arm = json.loads(Path(f"results/2026-12-26-s38/flip/evals/{name}_seed{seed}.json").read_text())["per_episode"]
    a, b = sum(e["success"] for e in shipped), sum(e["success"] for e in arm)
    only_shipped = sum(x["success"] and not y["success"] for x, y in zip(shipped, arm, strict=True))
    only_arm = sum(y["success"] and not x["success"] for x, y in zip(shipped, arm, strict=True))
    print(f"seed {seed}: shipped {a}, {name} {b}")
    totals = [totals[0] + a, totals[1] + b, totals[2] + only_shipped, totals[3] + only_arm]
print(f"seeds {seeds}: shipped {totals[0]}, {name} {totals[1]} of {40 * len(seeds)}; only shipped {totals[2]}, "
      f"only {name} {totals[3]}, McNemar p = {mcnemar_p(totals[2], totals[3]):.3f}")
