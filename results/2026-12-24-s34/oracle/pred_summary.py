"""Summarises predictability.py's output: how much of the nominal lookahead's gain survives a perturbed world.
  python results/2026-12-24-s34/oracle/pred_summary.py FILE.jsonl"""
import json
import sys

import numpy as np

rows = [json.loads(line) for line in open(sys.argv[1])]
gain_nominal, gain_kept, corr, gain_world_best = [], [], [], []
for r in rows:
    nominal = np.array(r["nominal_cm"])
    pick = int(np.argmin(nominal))  # the lookahead's choice in the nominal world
    gain_nominal.append(nominal[0] - nominal[pick])
    for world in r["perturbed_cm"]:
        world = np.array(world)
        gain_kept.append(world[0] - world[pick])  # the same choice, judged in a perturbed world
        gain_world_best.append(world[0] - world.min())
        if nominal.std() > 1e-6 and world.std() > 1e-6:
            corr.append(np.corrcoef(nominal, world)[0, 1])
print(f"{len(rows)} states; nominal lookahead gain over the policy's pick: mean {np.mean(gain_nominal):.2f} cm")
print(f"  the same choice in a perturbed world gains {np.mean(gain_kept):.2f} cm "
      f"(that world's own best: {np.mean(gain_world_best):.2f} cm)")
print(f"  correlation of candidates' outcomes, nominal against perturbed: median {np.median(corr):.2f} "
      f"(n={len(corr)})")
