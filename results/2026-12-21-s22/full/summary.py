"""Prints each eval JSON's headline and its successes by object: python summary.py FILE..."""
import json
import sys
from collections import Counter

for path in sys.argv[1:]:
    d = json.load(open(path))
    pe = d["per_episode"]
    wins, seen = Counter(e["object"] for e in pe if e["success"]), Counter(e["object"] for e in pe)
    lo, hi = d["ci95"]
    print(f"{path}: {d['task']} {d['sim']} {d['fidelity']} seed {d['seed']}: {100 * d['success_rate']:.1f} % "
          f"({100 * lo:.0f}-{100 * hi:.0f} %), flow {100 * d['mean_final_flow_m']:.1f} cm, unreachable "
          f"{d['unreachable']}, falls {d['falls']}, {d['wall_s']:.0f} s")
    print("   ", {k: f"{wins[k]}/{v}" for k, v in sorted(seen.items())})
