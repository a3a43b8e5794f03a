"""Pairs the re-centring screen's runs (PREFIX_*, e.g. rc06: `--recentre-m 0.06`) with the default acting path's
on the same episodes (the screen's default_* where it ran one, else legmanip 0.1.42's default run of session 43,
results/2026-12-29-s41/default42/evals/d42_*: the same code path without re-centring): per task, each seed's wins, the episodes each side wins alone, McNemar's p,
walks, falls, mean final flow.

    python results/2026-12-30-s44/recentre/pair.py [PREFIX ...]
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

EVALS = HERE / "evals"
DEFAULT42 = HERE.parents[1] / "2026-12-29-s41" / "default42" / "evals"


def default_file(task: str, seed: str) -> Path:
    here = EVALS / f"default_{task}_seed{seed}.json"
    if here.is_file():
        return here
    return DEFAULT42 / f"d42_{task}__ours__mujoco{'' if seed == '0' else '_seed' + seed}.json"

SCREEN_SEEDS = {"14", "15"}  # the box-flip-push seeds the distance was chosen on; the rest confirm it
for prefix, group in ((p, g) for p in sys.argv[1:] or ["rc06", "rc08", "rc10", "rc13"]
                      for g in ("screen", "confirmation")):
    for task in ("box-flip-push", "multi-push-fixed", "multi-push-random", "box-push-random", "box-push-fixed"):
        totals, only_a, only_b, rows, walks, falls, flows = [0, 0], [], [], [], [0, 0], [0, 0], [0.0, 0.0]
        files = sorted(EVALS.glob(f"{prefix}_{task}_seed*.json"), key=lambda f: int(f.stem.rsplit("seed", 1)[1]))
        for b in files:
            seed = b.stem.rsplit("seed", 1)[1]
            if (group == "screen") != (task == "box-flip-push" and seed in SCREEN_SEEDS):
                continue
            a = default_file(task, seed)
            if not a.is_file():
                continue
            x, y = paired(a, b)
            data = [load(f) for f in (a, b)]
            won = [sum(e["success"] for e in d["per_episode"]) for d in data]
            totals = [t + w for t, w in zip(totals, won, strict=True)]
            walks = [t + d["walks"] for t, d in zip(walks, data, strict=True)]
            falls = [t + d["falls"] for t, d in zip(falls, data, strict=True)]
            flows = [t + d["mean_final_flow_m"] for t, d in zip(flows, data, strict=True)]
            only_a += [(seed, i) for i in x]
            only_b += [(seed, i) for i in y]
            rows.append(f"{seed}: {won[0]} -> {won[1]}")
        n = len(rows)
        if n:
            print(f"{prefix} {task} ({group}): {', '.join(rows)}; {totals[0]} -> {totals[1]} of {40 * n}; walks {walks[0]} -> "
                  f"{walks[1]}; falls {falls[0]} -> {falls[1]}; mean final flow {100 * flows[0] / n:.1f} -> "
                  f"{100 * flows[1] / n:.1f} cm; won by the default alone {len(only_a)}, by {prefix} alone "
                  f"{len(only_b)}, McNemar p = {mcnemar_p(len(only_a), len(only_b)):.3f}")
