"""Pairs a flip arm's files (evals/NAME_seed*.json) with a baseline's over the same seeds and prints per seed and the
exact McNemar p over all. Baselines: `shipped`, the flip ranker shipped before legmanip 0.1.38 (sessions 36-37's
files; seeds 7-10 from this session's evals/shipped_seed*.json); `shipped10`, the 10-member one shipped in 0.1.38;
`bundled`, the flip policy's own pick
(the files session 36's and 37's pairings used).

Usage: python pair_arm.py NAME [--against shipped|shipped10|bundled] [SEED ...]   (seeds 0-6 by default)
"""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, "tools")
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

EVALS = "results/2026-12-26-s38/flip/evals"
BASELINES = {
    "shipped": {s: f"results/2026-12-24-s36/flip/evals/r1fp10c0_seed{s}.json" for s in range(5)}
    | {s: f"results/2026-12-25-s37/flip/evals/r1c0_seed{s}.json" for s in (5, 6)}
    | {s: f"{EVALS}/shipped_seed{s}.json" for s in range(7, 11)},
    # the 10-member ranker shipped in legmanip 0.1.38 (evals/r1r2_seed*.json are its runs before it shipped)
    "shipped10": {s: f"{EVALS}/r1r2_seed{s}.json" for s in range(11)}
    | {s: f"{EVALS}/shipped10_seed{s}.json" for s in range(11, 13)},
    "bundled": {0: "results/2026-12-22-s30/recheck/box-flip-push__ours__mujoco__full.json",
                1: "results/2026-12-24-s32/kp/kp450_box-flip-push_seed1_full40.json",
                2: "results/2026-12-22-s29/screens/bundled_box-flip-push_seed2_full40.json",
                3: "results/2026-12-24-s32/kp/bundled_box-flip-push_seed3_full40.json",
                4: "results/2026-12-24-s32/kp/bundled_box-flip-push_seed4_full40.json",
                5: "results/2026-12-25-s37/flip/evals/bundled_seed5.json",
                6: "results/2026-12-25-s37/flip/evals/bundled_seed6.json"},
}
parser = argparse.ArgumentParser()
parser.add_argument("name")
parser.add_argument("seeds", nargs="*", type=int)
parser.add_argument("--against", default="shipped", choices=sorted(BASELINES))
args = parser.parse_intermixed_args()
seeds = args.seeds or list(range(7))
totals = [0, 0, 0, 0]
for seed in seeds:
    base, arm = Path(BASELINES[args.against][seed]), Path(f"{EVALS}/{args.name}_seed{seed}.json")
    a, b = (sum(e["success"] for e in load(path)["per_episode"]) for path in (base, arm))
    only_base, only_arm = (len(won) for won in paired(base, arm))
    print(f"seed {seed}: {args.against} {a}, {args.name} {b}")
    totals = [totals[0] + a, totals[1] + b, totals[2] + only_base, totals[3] + only_arm]
print(f"seeds {seeds}: {args.against} {totals[0]}, {args.name} {totals[1]} of {40 * len(seeds)}; only {args.against} "
      f"{totals[2]}, only {args.name} {totals[3]}, McNemar p = {mcnemar_p(totals[2], totals[3]):.2g}")
