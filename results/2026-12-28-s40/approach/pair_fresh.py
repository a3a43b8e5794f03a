"""Pairs the fresh multi-push-random seeds (fresh/: base = no walks, wc = walking alone, wr10 / wr20 = walking with
push_reach_m 0.01 / 0.02): per seed and total wins, the episodes each side wins alone, McNemar's p, walks.

    python results/2026-12-28-s40/approach/pair_fresh.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

for a_name, b_name in (("base", "wr10"), ("base", "wr20"), ("wr10", "wr20"), ("base", "wc"), ("wc", "wr10")):
    totals, only_a, only_b, walks, rows = [0, 0], [], [], 0, []
    for seed in range(5, 10):
        a, b = (HERE / "fresh" / f"{name}_seed{seed}.json" for name in (a_name, b_name))
        if not (a.is_file() and b.is_file()):
            continue
        x, y = paired(a, b)
        won = [sum(e["success"] for e in load(f)["per_episode"]) for f in (a, b)]
        totals = [totals[0] + won[0], totals[1] + won[1]]
        walks += load(b)["walks"]
        only_a += [(seed, i) for i in x]
        only_b += [(seed, i) for i in y]
        rows.append(f"{seed}: {won[0]} -> {won[1]}")
    print(f"{a_name} -> {b_name}: {', '.join(rows)}; {totals[0]} -> {totals[1]} of {40 * len(rows)}; walks {walks}; "
          f"won by {a_name} only {only_a}, by {b_name} only {only_b}; "
          f"McNemar p = {mcnemar_p(len(only_a), len(only_b)):.3f}")
