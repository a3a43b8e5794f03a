"""Paired comparison of registration methods on ptreg's task benchmark, with an exact McNemar test.

    python tools/ptreg_paired.py --seeds 0 1 2 3 4 --n 200 --against icp \
        --rpmnet new=packages/ptreg/src/ptreg/checkpoints/rpmnet.pt [--rpmnet old=PATH ...]

Every method sees the same cases (`ptreg.evaluate.benchmark_cases(n, seed)` for each seed, the cases of
`python -m ptreg eval --n N --seed S`); success is the benchmark's (rotation < 10 deg, translation < 1 cm).
Prints one JSON object: success rate per method and, for each RPM-Net checkpoint against `--against`, the
cases only it solved, the cases only the other solved, and the two-sided exact McNemar p-value.
"""

from __future__ import annotations

import argparse
import json
from math import comb

import numpy as np

from ptreg.evaluate import benchmark_cases, evaluate_cases


def mcnemar_exact(a: np.ndarray, b: np.ndarray) -> dict:
    """Discordant counts of two paired boolean arrays and the two-sided exact (binomial) McNemar p-value."""
    only_a, only_b = int((a & ~b).sum()), int((~a & b).sum())
    n = only_a + only_b
    p = min(1.0, 2 * sum(comb(n, i) for i in range(min(only_a, only_b) + 1)) / 2**n) if n else 1.0
    return {"only_first": only_a, "only_second": only_b, "p_two_sided": p}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--n", type=int, default=200)
    parser.add_argument("--against", default="icp")
    parser.add_argument("--rpmnet", nargs="+", required=True, metavar="NAME=PATH")
    args = parser.parse_args()
    checkpoints = dict(item.split("=", 1) for item in args.rpmnet)
    runs = {args.against: {}} | {name: {"checkpoint": path} for name, path in checkpoints.items()}
    hits: dict[str, list[np.ndarray]] = {name: [] for name in runs}
    for seed in args.seeds:
        cases = benchmark_cases(args.n, seed)
        for name, opts in runs.items():
            method = args.against if name == args.against else "rpmnet"
            hits[name].append(evaluate_cases(method, cases, seed, **opts).success)
    arrays = {name: np.concatenate(v) for name, v in hits.items()}
    print(json.dumps({
        "cases": len(arrays[args.against]), "seeds": args.seeds, "n_per_seed": args.n,
        "success_rate": {name: float(v.mean()) for name, v in arrays.items()},
        "paired": {f"{name} vs {args.against}": mcnemar_exact(arrays[name], arrays[args.against])
                   for name in checkpoints},
    }))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
