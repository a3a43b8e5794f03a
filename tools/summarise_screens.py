"""Summarises `legmanip eval --json` files, e.g. the screens `tools/screen_full.sh` writes.

  python tools/summarise_screens.py [DIR ...]            a line per file: wins, mean final flow, unreachable, falls
  python tools/summarise_screens.py --by-object FILE ...  successes by object, each episode's final flow (cm)
  python tools/summarise_screens.py --pair A.json B.json  the episodes one file wins and the other loses, and the
                                                          exact McNemar p-value of that split
  pooled_pairs([(label, A, B), ...])                      one line pooling several such pairs (for results scripts)

Several sessions' results/ folders carried their own copy of the first and last of these; this is the one to use.
"""

from __future__ import annotations

import argparse
import json
import math
from collections import defaultdict
from pathlib import Path


def load(path: Path) -> dict:
    """Returns one eval file's JSON; ValueError naming the file when it holds no per-episode rows."""
    data = json.loads(Path(path).read_text())
    if "per_episode" not in data:
        raise ValueError(f"{path} is not a `legmanip eval --json` file (no per_episode)")
    return data


def headline(path: Path) -> str:
    """Returns a file's one-line summary."""
    d = load(path)
    won = round(d["success_rate"] * d["episodes"])
    return (f"{path.name:60s} {won:3d}/{d['episodes']}  flow {d['mean_final_flow_m'] * 100:.1f} cm  "
            f"unreachable {d['unreachable']}  falls {d['falls']}")


def by_object(path: Path) -> list[str]:
    """Returns one line per object: wins of episodes, then each episode's final flow (cm)."""
    episodes = defaultdict(list)
    for e in load(path)["per_episode"]:
        episodes[e["object"]].append(e)
    return [f"  {name:28s} {sum(e['success'] for e in rows)}/{len(rows)}  "
            + " ".join(f"{e['final_flow_m'] * 100:.1f}" for e in rows) for name, rows in sorted(episodes.items())]


def paired(a: Path, b: Path) -> tuple[list[int], list[int]]:
    """Returns (episodes won by `a` only, episodes won by `b` only); ValueError if they hold other episodes."""
    first, second = load(a)["per_episode"], load(b)["per_episode"]
    if [e["index"] for e in first] != [e["index"] for e in second] or load(a)["seed"] != load(b)["seed"]:
        raise ValueError(f"{a} and {b} do not hold the same episodes")
    only_a = [e["index"] for e, f in zip(first, second, strict=True) if e["success"] and not f["success"]]
    only_b = [f["index"] for e, f in zip(first, second, strict=True) if f["success"] and not e["success"]]
    return only_a, only_b


def mcnemar_p(only_a: int, only_b: int) -> float:
    """Returns the two-sided exact McNemar p-value of a paired split: the chance, were both equally good, that the
    episodes won by one only split at least this unevenly (binomial, n = only_a + only_b, p = 1/2); 1.0 for none."""
    n, k = only_a + only_b, min(only_a, only_b)
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2 ** n
    return min(1.0, 2.0 * tail)


def pooled_pairs(pairs: list[tuple[str, Path, Path]]) -> str:
    """Returns one line pooling paired files (label, A, B), e.g. one pair a seed: each label's wins A -> B, the
    totals, walks, falls and mean final flow (cm; the files' means averaged), the episodes won by A alone and by B
    alone, and the exact McNemar p of that split. ValueError for no pairs or a pair of other episodes."""
    if not pairs:
        raise ValueError("pooled_pairs needs at least one pair of files")
    rows, won, walks, falls, flows, only = [], [0, 0], [0, 0], [0, 0], [0.0, 0.0], [0, 0]
    for label, a, b in pairs:
        only_a, only_b = paired(a, b)
        data = [load(a), load(b)]
        wins = [sum(e["success"] for e in d["per_episode"]) for d in data]
        rows.append(f"{label}: {wins[0]} -> {wins[1]}")
        for k, d in enumerate(data):
            won[k] += wins[k]
            walks[k] += d.get("walks", 0)
            falls[k] += d["falls"]
            flows[k] += d["mean_final_flow_m"]
        only = [only[0] + len(only_a), only[1] + len(only_b)]
    n = sum(len(load(a)["per_episode"]) for _, a, _ in pairs)
    return (f"{', '.join(rows)}; {won[0]} -> {won[1]} of {n}; walks {walks[0]} -> {walks[1]}; falls {falls[0]} -> "
            f"{falls[1]}; mean final flow {100 * flows[0] / len(pairs):.1f} -> {100 * flows[1] / len(pairs):.1f} cm; "
            f"won by A alone {only[0]}, by B alone {only[1]}, McNemar p = {mcnemar_p(*only):.3f}")


def main(argv: list[str] | None = None) -> int:
    """Prints the summaries asked for."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("paths", nargs="*", type=Path, default=[Path("runs/screens")])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--by-object", action="store_true")
    mode.add_argument("--pair", action="store_true")
    args = parser.parse_args(argv)
    if args.pair:
        if len(args.paths) != 2:
            parser.error("--pair takes two files")
        only_a, only_b = paired(*args.paths)
        print(f"won by the first only: {only_a}\nwon by the second only: {only_b}\n"
              f"exact McNemar p = {mcnemar_p(len(only_a), len(only_b)):.3f}")
        return 0
    files = [f for p in args.paths for f in (sorted(p.glob("*.json")) if p.is_dir() else [p])]
    for path in files:
        print(headline(path))
        if args.by_object:
            print("\n".join(by_object(path)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
