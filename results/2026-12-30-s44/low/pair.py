"""Pairs the low-contact screen (low40_*) with the default path on the same episodes (default_*). A: the default,
B: low40.

    python results/2026-12-30-s44/low/pair.py
"""
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import pooled_pairs  # noqa: E402

EVALS = HERE / "evals"
pairs = [(b.stem.rsplit("seed", 1)[1], EVALS / b.name.replace("low40_", "default_"), b)
         for b in sorted(EVALS.glob("low40_multi-push-fixed_seed*.json"))]
print(f"low40 multi-push-fixed: {pooled_pairs(pairs)}")
for _, _, b in pairs:
    print(f"  {b.stem}: {json.loads(b.read_text())['map_constraint']['constraint_stats']}")
