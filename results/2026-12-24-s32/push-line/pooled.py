"""Pooled paired comparison of the push line against the bundled acting over every (task, seed) screened:
  python results/2026-12-24-s32/push-line/pooled.py
Prints each pair's wins and the exact McNemar p over all the pooled discordant episodes."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

L = Path("results/2026-12-24-s32/push-line")
BASELINES = {
    1: Path("results/2026-12-22-s29/screens/bundled_{task}_seed1_full40.json"),
    2: Path("results/2026-12-21-s24/long-ft/mpr_long_2200_{task}_seed2_full40.json"),
    0: Path("results/2026-12-21-s23/flat-ft/mpr_long_2200_{task}_seed0_full40.json"),
    3: L / "bundled_{task}_seed3_full40.json",
    4: L / "bundled_{task}_seed4_full40.json",
}
only_base = only_line = wins_base = wins_line = 0
for seed, pattern in BASELINES.items():
    for task in ("multi-push-fixed", "multi-push-random"):
        base, line = Path(str(pattern).format(task=task)), L / f"line15_{task}_seed{seed}_full40.json"
        if not (base.exists() and line.exists()):
            continue
        a, b = paired(base, line)
        wb = round(load(base)["success_rate"] * 40)
        wl = round(load(line)["success_rate"] * 40)
        print(f"{task} seed {seed}: bundled {wb}, push line {wl} (won by one only: {len(a)} / {len(b)})")
        only_base, only_line, wins_base, wins_line = only_base + len(a), only_line + len(b), wins_base + wb, wins_line + wl
print(f"pooled: bundled {wins_base}, push line {wins_line}; discordant {only_base} / {only_line}, "
      f"exact McNemar p = {mcnemar_p(only_base, only_line):.3f}")
