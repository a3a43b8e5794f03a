"""Pairs a multi arm's files (evals/NAME_TASK_seed*.json) with the shipped multi ranker's runs of the same episodes
(session 35's dagger/evals/ens5_TASK_seed*.json) per task and prints the splits and exact McNemar p.

Usage: python pair.py NAME SEED [SEED ...]
"""
import sys
from pathlib import Path

sys.path.insert(0, "tools")
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

name, seeds = sys.argv[1], [int(s) for s in sys.argv[2:]]
for task in ("multi-push-random", "multi-push-fixed"):
    totals, per_seed = [0, 0, 0, 0], []
    for seed in seeds:
        arm_path = Path(f"results/2026-12-26-s38/multi/evals/{name}_{task}_seed{seed}.json")
        if not arm_path.exists():
            continue
        base_path = Path(f"results/2026-12-24-s35/dagger/evals/ens5_{task}_seed{seed}.json")
        x, y = (sum(e["success"] for e in load(path)["per_episode"]) for path in (base_path, arm_path))
        only_base, only_arm = (len(won) for won in paired(base_path, arm_path))
        totals = [totals[0] + x, totals[1] + y, totals[2] + only_base, totals[3] + only_arm]
        per_seed.append(f"{seed}: {x} -> {y}")
    if per_seed:
        print(f"{task}: {', '.join(per_seed)}; shipped {totals[0]} -> {name} {totals[1]}; only shipped {totals[2]}, "
              f"only {name} {totals[3]}, McNemar p = {mcnemar_p(totals[2], totals[3]):.2g}")
