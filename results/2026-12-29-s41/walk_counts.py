"""Wins by walks an episode on the default acting path's runs on seeds no earlier session chose anything on
(box-flip-push 11-13, multi-push-random 10-12: the flip probe's and the pull screen's default files).

    python results/2026-12-29-s41/walk_counts.py
"""
import json
from collections import defaultdict
from pathlib import Path

HERE = Path(__file__).resolve().parent
FILES = {"box-flip-push": [HERE / "flip" / "probe_flip_seed11.json"]
         + [HERE / "pull" / "evals" / f"default_box-flip-push_seed{s}.json" for s in (12, 13)],
         "multi-push-random": [HERE / "pull" / "evals" / f"default_multi-push-random_seed{s}.json" for s in (10, 11, 12)]}

for task, files in FILES.items():
    tally = defaultdict(lambda: [0, 0])  # walks -> [won, episodes]
    for f in files:
        for ep in json.loads(f.read_text())["per_episode"]:
            row = tally[min(ep["walks"], 2)]
            row[0] += ep["success"]
            row[1] += 1
    print(task + ": " + ", ".join(f"{'2+' if k == 2 else k} walks {w} of {n}" for k, (w, n) in sorted(tally.items())))
