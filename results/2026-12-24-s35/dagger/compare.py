"""Pairs a chooser's eval JSON with the bundled policy's on the same episodes (seeds 0-2) and prints the totals,
the episodes only one of them wins and McNemar's exact p.

  python compare.py PATTERN [SEEDS]     (e.g. "evals/ens5_{task}_seed{seed}.json" 0,1,2,3,4; from this folder)
"""

import json
import pathlib
import sys
from math import comb

HERE = pathlib.Path(__file__).resolve().parent
RESULTS = HERE.parents[1]
BUNDLED = {  # the bundled multi policy's runs on these episodes with the current code
    ("multi-push-fixed", 0): "2026-12-22-s30/recheck/multi-push-fixed__ours__mujoco__full.json",
    ("multi-push-random", 0): "2026-12-22-s30/recheck/multi-push-random__ours__mujoco__full.json",
    ("multi-push-fixed", 1): "2026-12-22-s29/screens/bundled_multi-push-fixed_seed1_full40.json",
    ("multi-push-random", 1): "2026-12-22-s29/screens/bundled_multi-push-random_seed1_full40.json",
    ("multi-push-fixed", 2): "2026-12-21-s24/long-ft/mpr_long_2200_multi-push-fixed_seed2_full40.json",
    ("multi-push-random", 2): "2026-12-21-s24/long-ft/mpr_long_2200_multi-push-random_seed2_full40.json",
    **{(task, seed): f"2026-12-24-s32/push-line/bundled_{task}_seed{seed}_full40.json"
       for task in ("multi-push-fixed", "multi-push-random") for seed in (3, 4)}}


def mcnemar(b: int, c: int) -> float:
    n = b + c
    return 1.0 if n == 0 else min(1.0, 2 * sum(comb(n, i) for i in range(min(b, c) + 1)) / 2 ** n)


pattern = sys.argv[1]
seeds = [int(x) for x in sys.argv[2].split(",")] if len(sys.argv) > 2 else [0, 1, 2]
for task in ("multi-push-fixed", "multi-push-random"):
    totals, only_bundled, only_new, per_seed = [0, 0], 0, 0, []
    for seed in seeds:
        base = json.load(open(RESULTS / BUNDLED[(task, seed)]))["per_episode"]
        new = json.load(open(HERE / pattern.format(task=task, seed=seed)))["per_episode"]
        if [e["object"] for e in base] != [e["object"] for e in new]:
            raise ValueError(f"{task} seed {seed}: the episodes differ")
        wins = sum(e["success"] for e in base), sum(e["success"] for e in new)
        per_seed.append(f"{wins[0]}->{wins[1]}")
        totals = [totals[0] + wins[0], totals[1] + wins[1]]
        only_bundled += sum(a["success"] and not b["success"] for a, b in zip(base, new, strict=True))
        only_new += sum(b["success"] and not a["success"] for a, b in zip(base, new, strict=True))
    print(f"{task}: seeds {seeds} {', '.join(per_seed)}; {totals[0]} -> {totals[1]} of {40 * len(seeds)}; only bundled "
          f"{only_bundled}, only new {only_new}, McNemar p = {mcnemar(only_bundled, only_new):.3f}")
