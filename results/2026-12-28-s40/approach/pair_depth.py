"""Pairs the push-reach depth screen with the same episodes at push_reach_m 0.01, all walking closer: 0.02 and 0.03
against 0.01 on multi-push-random seeds 0-9 (seeds 0-4: evals/ and depth/; 5-9: fresh/ and depth/), 0.02 on
box-flip-push seeds 0-2. Per seed and total wins, McNemar's p, walks.

    python results/2026-12-28-s40/approach/pair_depth.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402


def run_file(task: str, depth_cm: int, seed: int) -> Path:
    if seed >= 5:  # the fresh seeds (multi-push-random only)
        return HERE / ("fresh" if depth_cm < 30 else "depth") / (
            f"wr{depth_cm}_seed{seed}.json" if depth_cm < 30 else f"wr{depth_cm}_{task}_ours_seed{seed}.json")
    if depth_cm == 10:
        return HERE / "evals" / f"wr_{task}_ours_seed{seed}.json"
    return HERE / "depth" / f"wr{depth_cm}_{task}_ours_seed{seed}.json"


for task, depth_cm, seeds in (("multi-push-random", 20, range(10)), ("multi-push-random", 30, range(10)),
                              ("box-flip-push", 20, range(3))):
    totals, only_a, only_b, walks, rows = [0, 0], [], [], [0, 0], []
    for seed in seeds:
        a, b = run_file(task, 10, seed), run_file(task, depth_cm, seed)
        if not (a.is_file() and b.is_file()):
            continue
        x, y = paired(a, b)
        won = [sum(e["success"] for e in load(f)["per_episode"]) for f in (a, b)]
        totals = [totals[0] + won[0], totals[1] + won[1]]
        walks = [walks[0] + load(a)["walks"], walks[1] + load(b)["walks"]]
        only_a += [(seed, i) for i in x]
        only_b += [(seed, i) for i in y]
        rows.append(f"{seed}: {won[0]} -> {won[1]}")
    print(f"{task}, push_reach_m 0.01 -> 0.{depth_cm // 10 * 1:02d}: {', '.join(rows)}; {totals[0]} -> {totals[1]} "
          f"of {40 * len(rows)}; walks {walks[0]} -> {walks[1]}; won at 0.01 only {only_a}, at the other only "
          f"{only_b}; McNemar p = {mcnemar_p(len(only_a), len(only_b)):.3f}")
