"""Pairs pybullet/bundled_*.json with rerank_*.json (same episodes) per task over the seeds given; McNemar.

  python pair.py 0,1,2
"""

import json
import pathlib
import sys
from math import comb

HERE = pathlib.Path(__file__).resolve().parent
seeds = [int(x) for x in sys.argv[1].split(",")]
for task in ("multi-push-random", "multi-push-fixed"):
    totals, lost, gained, per_seed = [0, 0], 0, 0, []
    for seed in seeds:
        a = json.load(open(HERE / f"bundled_{task}_seed{seed}.json"))["per_episode"]
        b = json.load(open(HERE / f"rerank_{task}_seed{seed}.json"))["per_episode"]
        if [e["object"] for e in a] != [e["object"] for e in b]:
            raise ValueError(f"{task} seed {seed}: the episodes differ")
        wins = sum(e["success"] for e in a), sum(e["success"] for e in b)
        per_seed.append(f"{wins[0]}->{wins[1]}")
        totals = [totals[0] + wins[0], totals[1] + wins[1]]
        lost += sum(x["success"] and not y["success"] for x, y in zip(a, b, strict=True))
        gained += sum(y["success"] and not x["success"] for x, y in zip(a, b, strict=True))
    n = lost + gained
    p = 1.0 if n == 0 else min(1.0, 2 * sum(comb(n, i) for i in range(min(lost, gained) + 1)) / 2 ** n)
    print(f"{task}: seeds {seeds} {', '.join(per_seed)}; {totals[0]} -> {totals[1]} of {40 * len(seeds)}; "
          f"lost {lost}, gained {gained}, McNemar p = {p:.3f}")
