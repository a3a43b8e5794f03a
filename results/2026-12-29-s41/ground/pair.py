"""Pairs the ground clamp's run (evals/gc_left_right_seed0.json) with session 40's unclamped run of the same
episodes (left-leg-only, object offset right, seed 0, walking closer with the push-reach test): wins, falls,
unreachable contacts, McNemar's p.

    python results/2026-12-29-s41/ground/pair.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

old = HERE.parents[1] / "2026-12-28-s40" / "approach" / "items" / "wr_box-push-random__ours-left-leg__right.json"
new = HERE / "evals" / "gc_left_right_seed0.json"
a, b = load(old), load(new)
only_old, only_new = paired(old, new)
won = [sum(e["success"] for e in d["per_episode"]) for d in (a, b)]
print(f"left-leg-only, object right, seed 0: {won[0]} -> {won[1]} of {len(b['per_episode'])}; falls {a['falls']} -> "
      f"{b['falls']}; unreachable {a['unreachable']} -> {b['unreachable']}; walks {a['walks']} -> {b['walks']}; "
      f"lost {len(only_old)}, gained {len(only_new)}; McNemar p = {mcnemar_p(len(only_old), len(only_new)):.3f}")
