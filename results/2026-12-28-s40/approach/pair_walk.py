"""Pairs today's walk + push-reach runs (evals/wr_*) with session 39's walk-only runs and with the default acting
path (no walks) of the same episodes: per seed and total wins, episodes each wins alone, McNemar's p, walks.

    python results/2026-12-28-s40/approach/pair_walk.py box-flip-push ours 0 1 2 3 4
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE.parents[1]
sys.path.insert(0, str(RESULTS.parent / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

S39 = RESULTS / "2026-12-27-s39" / "walk"
BASE = {  # the default acting path's runs of the same episodes (no walks), as session 39's pair.py
    "box-flip-push": "2026-12-26-s38/flip/evals/r1r2_seed{seed}.json",
    "multi-push-random": "2026-12-24-s35/dagger/evals/ens5_multi-push-random_seed{seed}.json",
    "multi-push-fixed": {0: "2026-12-22-s30/recheck/multi-push-fixed__ours__mujoco__full.json",
                         1: "2026-12-22-s29/screens/bundled_multi-push-fixed_seed1_full40.json",
                         2: "2026-12-21-s24/long-ft/mpr_long_2200_multi-push-fixed_seed2_full40.json",
                         3: "2026-12-24-s32/push-line/bundled_multi-push-fixed_seed3_full40.json",
                         4: "2026-12-24-s32/push-line/bundled_multi-push-fixed_seed4_full40.json"},
    ("box-push-random", "ours"): "2026-12-21-s25/full/box-push-random__ours__mujoco__full.json",
    ("box-push-random", "planning"): "2026-12-21-s25/recheck/box-push-random__planning__mujoco.json",
}


def base_file(task: str, method: str, seed: int) -> Path:
    entry = BASE.get((task, method), BASE.get(task))
    return RESULTS / (entry[seed] if isinstance(entry, dict) else entry.format(seed=seed))


def walk_file(task: str, method: str, seed: int) -> Path:
    if task == "box-flip-push" and seed == 0:
        return S39 / "wc_flip_seed0.json"
    if task == "box-push-random":
        return S39 / "evals" / f"wc_{task}_{method}_seed{seed}.json"
    return S39 / "evals" / f"wc_{task}_seed{seed}.json"


task, method, seeds = sys.argv[1], sys.argv[2], [int(s) for s in sys.argv[3:]]
for name, reference in (("no walks", base_file), ("walks (s39)", walk_file)):
    totals, only_ref, only_new, walks, rows = [0, 0], [], [], 0, []
    for seed in seeds:
        new = HERE / "evals" / f"wr_{task}_{method}_seed{seed}.json"
        if not new.exists():
            continue
        ref = reference(task, method, seed)
        a, b = paired(ref, new)
        won = [sum(e["success"] for e in load(f)["per_episode"]) for f in (ref, new)]
        totals = [totals[0] + won[0], totals[1] + won[1]]
        only_ref += [(seed, i) for i in a]
        only_new += [(seed, i) for i in b]
        walks += load(new)["walks"]
        rows.append(f"{seed}: {won[0]} -> {won[1]}")
    print(f"{task} {method} against {name}, seeds {[int(r.split(':')[0]) for r in rows]}: {', '.join(rows)}; {totals[0]} -> {totals[1]} of "
          f"{40 * len(rows)}; walks {walks}; won by the reference only {only_ref}, with walks + push reach only "
          f"{only_new}; McNemar p = {mcnemar_p(len(only_ref), len(only_new)):.3f}")
