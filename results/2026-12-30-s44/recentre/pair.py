"""Pairs the re-centring screen's runs (PREFIX_*, e.g. rc06: `--recentre-m 0.06`) with the default acting path's
on the same episodes (the screen's default_* where it ran one, else legmanip 0.1.42's default run of session 43,
results/2026-12-29-s41/default42/evals/d42_*: the same code path without re-centring): per task, the screen's seeds
(box-flip-push 14-15) apart from the confirmation's, each seed's wins, the totals, the episodes each side wins
alone and McNemar's p (A: the default, B: PREFIX).

    python results/2026-12-30-s44/recentre/pair.py [PREFIX ...]

Then the flip ranker under re-centring: rc10_* against rc10norank_* (`--rerank none`).
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2] / "tools"))
from summarise_screens import pooled_pairs  # noqa: E402

EVALS = HERE / "evals"
DEFAULT42 = HERE.parents[1] / "2026-12-29-s41" / "default42" / "evals"
SCREEN_SEEDS = {"14", "15"}  # the box-flip-push seeds the distance was chosen on; the rest confirm it
TASKS = ("box-flip-push", "multi-push-fixed", "multi-push-random", "box-push-random", "box-push-fixed")


def default_file(task: str, seed: str) -> Path:
    here = EVALS / f"default_{task}_seed{seed}.json"
    if here.is_file():
        return here
    return DEFAULT42 / f"d42_{task}__ours__mujoco{'' if seed == '0' else '_seed' + seed}.json"


for prefix in sys.argv[1:] or ["rc06", "rc08", "rc10", "rc13"]:
    for group in ("screen", "confirmation"):
        for task in TASKS:
            pairs = []
            for b in sorted(EVALS.glob(f"{prefix}_{task}_seed*.json"), key=lambda f: int(f.stem.rsplit("seed", 1)[1])):
                seed = b.stem.rsplit("seed", 1)[1]
                if (group == "screen") == (task == "box-flip-push" and seed in SCREEN_SEEDS):
                    pairs.append((seed, default_file(task, seed), b))
            if pairs:
                print(f"{prefix} {task} ({group}): {pooled_pairs(pairs)}")

# The flip ranker under re-centring: rc10_* (A, acting with it, the default) against rc10norank_* (B, --rerank none)
norank = [(seed, EVALS / f"rc10_box-flip-push_seed{seed}.json", EVALS / f"rc10norank_box-flip-push_seed{seed}.json")
          for seed in sorted(SCREEN_SEEDS) if (EVALS / f"rc10norank_box-flip-push_seed{seed}.json").is_file()]
if norank:
    print(f"rc10 with the flip ranker (A) against rc10norank, --rerank none (B), box-flip-push (screen): "
          f"{pooled_pairs(norank)}")
