"""Counts, per probe log, the executed steps (reach test passed) whose push left the object where it was
(moved < 3 mm: the foot never met it), the steps refused as unreachable, and where each happened (won or lost
episodes), from approach_probe.py's STEP lines and the eval JSON beside each log."""
import glob
import json
import sys

import numpy as np

for log in sorted(glob.glob(sys.argv[1] if len(sys.argv) > 1 else "probe_*.log")):
    steps, episode, rows = [], 0, []
    for line in open(log):
        if line.startswith("STEP "):
            rec = json.loads(line[5:])
            if rec["step"] == 1 and steps:
                rows.append(steps)
                steps = []
            steps.append(rec)
    if steps:
        rows.append(steps)
    try:
        result = json.load(open(log.replace(".log", ".json")))
        won = [e["success"] for e in result["per_episode"]]
    except (OSError, json.JSONDecodeError):
        won = [None] * len(rows)
    executed = [r for ep in rows for r in ep if not r["unreachable"] and not r["fell"]]
    still = [r for r in executed if np.linalg.norm(r["moved"][:2]) < 0.003]
    hits = [r for r in executed if r["hits"] > 0]
    print(f"{log}: {len(rows)} episodes, {sum(len(e) for e in rows)} steps, {len(executed)} executed, "
          f"{sum(r['unreachable'] for ep in rows for r in ep)} unreachable; executed steps that moved nothing: "
          f"{len(still)}; approach through the object: {len(hits)} "
          f"(moved {np.mean([np.linalg.norm(r['moved'][:2]) for r in hits]) if hits else float('nan'):.3f} m mean)")
    for i, ep in enumerate(rows):
        n_still = sum(1 for r in ep if not r["unreachable"] and np.linalg.norm(r["moved"][:2]) < 0.003)
        n_unr = sum(r["unreachable"] for r in ep)
        if n_still or n_unr:
            print(f"   ep {i} won={won[i] if i < len(won) else None} still={n_still} unreachable={n_unr}")
