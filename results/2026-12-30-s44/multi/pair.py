"""Pairs the shorter-push screen's runs (ms08_*: `--executor motion_scale_m=0.08`) with the default acting path's on
the same episodes (seed 13's default: recentre/evals/default_*; seed 14's: evals/default_*). A: the default, B: ms08.

    python results/2026-12-30-s44/multi/pair.py
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import pooled_pairs  # noqa: E402

pairs = []
for b in sorted((HERE / "evals").glob("ms08_multi-push-random_seed*.json")):
    seed = b.stem.rsplit("seed", 1)[1]
    a = next(f for f in (HERE / "evals" / f"default_multi-push-random_seed{seed}.json",
                         HERE.parent / "recentre" / "evals" / f"default_multi-push-random_seed{seed}.json") if f.is_file())
    pairs.append((seed, a, b))
print(f"ms08 multi-push-random: {pooled_pairs(pairs)}")
