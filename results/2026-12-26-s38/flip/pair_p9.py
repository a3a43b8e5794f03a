"""Pairs the shipped flip ranker acting over 9 pairs (evals/p9_seed*.json) with the same ranker over its 6
(sessions 36-37's files), seeds 0-6, and prints the split and its exact McNemar p."""
import json
import sys
from pathlib import Path

sys.path.insert(0, "tools")
from summarise_screens import mcnemar_p  # noqa: E402

SHIPPED = {s: f"results/2026-12-24-s36/flip/evals/r1fp10c0_seed{s}.json" for s in range(5)} | {
    s: f"results/2026-12-25-s37/flip/evals/r1c0_seed{s}.json" for s in (5, 6)}
totals = [0, 0, 0, 0]
for seed, path in SHIPPED.items():
    six = json.loads(Path(path).read_text())["per_episode"]
    nine = json.loads(Path(f"results/2026-12-26-s38/flip/evals/p9_seed{seed}.json").read_text())["per_episode"]
    a, b = sum(e["success"] for e in six), sum(e["success"] for e in nine)
    only6 = sum(x["success"] and not y["success"] for x, y in zip(six, nine, strict=True))
    only9 = sum(y["success"] and not x["success"] for x, y in zip(six, nine, strict=True))
    print(f"seed {seed}: 6 pairs {a}, 9 pairs {b}")
    totals = [totals[0] + a, totals[1] + b, totals[2] + only6, totals[3] + only9]
print(f"seeds 0-6: 6 pairs {totals[0]}, 9 pairs {totals[1]} of 280; only 6 pairs {totals[2]}, only 9 pairs "
      f"{totals[3]}, McNemar p = {mcnemar_p(totals[2], totals[3]):.3f}")
