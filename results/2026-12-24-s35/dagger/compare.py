"""Pairs a chooser's eval JSON with the bundled policy's on the same episodes (seeds 0-2) and prints the totals,
the episodes only one of them wins and McNemar's exact p (tools/summarise_screens.py's paired and mcnemar_p).

  python compare.py PATTERN [SEEDS]     (e.g. "evals/ens5_{task}_seed{seed}.json" 0,1,2,3,4; from this folder)
"""

import json
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS.parent / "tools"))
from summarise_screens import mcnemar_p, paired  # noqa: E402
BUNDLED = {  # the bundled multi policy's runs on these episodes with the current code
    ("multi-push-fixed", 0): "2026-12-22-s30/recheck/multi-push-fixed__ours__mujoco__full.json",
    ("multi-push-random", 0): "2026-12-22-s30/recheck/multi-push-random__ours__mujoco__full.json",
    ("multi-push-fixed", 1): "2026-12-22-s29/screens/bundled_multi-push-fixed_seed1_full40.json",
    ("multi-push-random", 1): "2026-12-22-s29/screens/bundled_multi-push-random_seed1_full40.json",
    ("multi-push-fixed", 2): "2026-12-21-s24/long-ft/mpr_long_2200_multi-push-fixed_seed2_full40.json",
    ("multi-push-random", 2): "2026-12-21-s24/long-ft/mpr_long_2200_multi-push-random_seed2_full40.json",
    **{(task, seed): f"2026-12-24-s32/push-line/bundled_{task}_seed{seed}_full40.json"
       for task in ("multi-push-fixed", "multi-push-random") for seed in (3, 4)}}


pattern = sys.argv[1]
seeds = [int(x) for x in sys.argv[2].split(",")] if len(sys.argv) > 2 else [0, 1, 2]
for task in ("multi-push-fixed", "multi-push-random"):
    totals, only_bundled, only_new, per_seed = [0, 0], 0, 0, []
    for seed in seeds:
        base_path, new_path = RESULTS / BUNDLED[(task, seed)], HERE / pattern.format(task=task, seed=seed)
        wins = [round(json.load(open(p))["success_rate"] * 40) for p in (base_path, new_path)]
        per_seed.append(f"{wins[0]}->{wins[1]}")
        totals = [totals[0] + wins[0], totals[1] + wins[1]]
        only_base, only_new_here = paired(base_path, new_path)  # raises where the episodes differ
        only_bundled += len(only_base)
        only_new += len(only_new_here)
    print(f"{task}: seeds {seeds} {', '.join(per_seed)}; {totals[0]} -> {totals[1]} of {40 * len(seeds)}; only bundled "
          f"{only_bundled}, only new {only_new}, McNemar p = {mcnemar_p(only_bundled, only_new):.3f}")
