"""Pairs pybullet/bundled_*.json with rerank_*.json (same episodes) per task over the seeds given; McNemar
(tools/summarise_screens.py's paired and mcnemar_p).

  python pair.py 0,1,2
"""

import json
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import mcnemar_p, paired  # noqa: E402
seeds = [int(x) for x in sys.argv[1].split(",")]
for task in ("multi-push-random", "multi-push-fixed"):
    totals, lost, gained, per_seed = [0, 0], 0, 0, []
    for seed in seeds:
        a, b = HERE / f"bundled_{task}_seed{seed}.json", HERE / f"rerank_{task}_seed{seed}.json"
        wins = [round(json.load(open(p))["success_rate"] * 40) for p in (a, b)]
        per_seed.append(f"{wins[0]}->{wins[1]}")
        totals = [totals[0] + wins[0], totals[1] + wins[1]]
        only_a, only_b = paired(a, b)  # raises where the episodes differ
        lost += len(only_a)
        gained += len(only_b)
    p = mcnemar_p(lost, gained)
    print(f"{task}: seeds {seeds} {', '.join(per_seed)}; {totals[0]} -> {totals[1]} of {40 * len(seeds)}; "
          f"lost {lost}, gained {gained}, McNemar p = {p:.3f}")
