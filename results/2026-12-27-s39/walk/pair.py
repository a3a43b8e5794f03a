"""Pairs the --walk-closer runs with the same episodes without walking (the default acting path of each task) and
prints per-seed and total wins, the episodes each wins alone, McNemar's p, and the walks.

    python results/2026-12-27-s39/walk/pair.py box-flip-push 0 1 2 3 4 5 6
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS.parent / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

BASE = {  # the default acting path's runs of the same episodes (no walks)
    "box-flip-push": "2026-12-26-s38/flip/evals/r1r2_seed{seed}.json",  # policy + the shipped 10-member ranker
    "multi-push-random": "2026-12-24-s35/dagger/evals/ens5_multi-push-random_seed{seed}.json",  # + the multi ranker
    "multi-push-fixed": {0: "2026-12-22-s30/recheck/multi-push-fixed__ours__mujoco__full.json",  # the policy alone
                         1: "2026-12-22-s29/screens/bundled_multi-push-fixed_seed1_full40.json",
                         2: "2026-12-21-s24/long-ft/mpr_long_2200_multi-push-fixed_seed2_full40.json",
                         3: "2026-12-24-s32/push-line/bundled_multi-push-fixed_seed3_full40.json",
                         4: "2026-12-24-s32/push-line/bundled_multi-push-fixed_seed4_full40.json"},
}


def walk_file(task: str, seed: int) -> Path:
    if task == "box-flip-push" and seed == 0:
        return HERE / "wc_flip_seed0.json"
    return HERE / "evals" / f"wc_{task}_seed{seed}.json"


task, seeds = sys.argv[1], [int(s) for s in sys.argv[2:]]
totals, only_base, only_walk, walks, rows = [0, 0], [], [], 0, []
for seed in seeds:
    base = BASE[task][seed] if isinstance(BASE[task], dict) else BASE[task].format(seed=seed)
    base, walked = RESULTS / base, walk_file(task, seed)
    a, b = paired(base, walked)
    won = [sum(e["success"] for e in load(f)["per_episode"]) for f in (base, walked)]
    totals = [totals[0] + won[0], totals[1] + won[1]]
    only_base += [(seed, i) for i in a]
    only_walk += [(seed, i) for i in b]
    walks += load(walked)["walks"]
    rows.append(f"{seed}: {won[0]} -> {won[1]}")
print(f"{task}, seeds {seeds}: {', '.join(rows)}; {totals[0]} -> {totals[1]} of {40 * len(seeds)}; walks {walks}; "
      f"won without walking only {only_base}, with walking only {only_walk}; "
      f"McNemar p = {mcnemar_p(len(only_base), len(only_walk)):.3f}")
