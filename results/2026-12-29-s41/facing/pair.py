"""Pairs a screen's runs with the default acting path's on the same episodes: per task, each seed's wins, the
episodes each side wins alone, McNemar's p, walks, falls, mean final flow.

    python results/2026-12-29-s41/facing/pair.py [PREFIX]   # PREFIX: the screen's file prefix (gf: the facing walk)
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

PREFIX = sys.argv[1] if len(sys.argv) > 1 else "gf"


def default_file(task: str, seed: int) -> Path:
    if task == "box-flip-push" and seed == 11:
        return HERE.parent / "flip" / "probe_flip_seed11.json"
    return HERE.parent / "pull" / "evals" / f"default_{task}_seed{seed}.json"


for task, seeds in (("box-flip-push", (11, 12, 13)), ("multi-push-random", (10, 11, 12))):
    totals, only_a, only_b, rows, walks, falls, flows = [0, 0], [], [], [], [0, 0], [0, 0], [0.0, 0.0]
    for seed in seeds:
        a, b = default_file(task, seed), HERE / "evals" / f"{PREFIX}_{task}_seed{seed}.json"
        if not (a.is_file() and b.is_file()):
            continue
        x, y = paired(a, b)
        data = [load(f) for f in (a, b)]
        won = [sum(e["success"] for e in d["per_episode"]) for d in data]
        totals = [t + w for t, w in zip(totals, won, strict=True)]
        walks = [t + d["walks"] for t, d in zip(walks, data, strict=True)]
        falls = [t + d["falls"] for t, d in zip(falls, data, strict=True)]
        flows = [t + d["mean_final_flow_m"] for t, d in zip(flows, data, strict=True)]
        only_a += [(seed, i) for i in x]
        only_b += [(seed, i) for i in y]
        rows.append(f"{seed}: {won[0]} -> {won[1]}")
    n = len(rows)
    if n:
        print(f"{task}: {', '.join(rows)}; {totals[0]} -> {totals[1]} of {40 * n}; walks {walks[0]} -> {walks[1]}; "
              f"falls {falls[0]} -> {falls[1]}; mean final flow {100 * flows[0] / n:.1f} -> {100 * flows[1] / n:.1f} cm; "
              f"won by default only {only_a}, by {PREFIX} only {only_b}; "
              f"McNemar p = {mcnemar_p(len(only_a), len(only_b)):.3f}")
