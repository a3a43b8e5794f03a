"""Prints each eval JSON's headline and its successes by object: python summary.py FILE..."""
import json
import sys
from collections import defaultdict

for path in sys.argv[1:]:
    d = json.load(open(path))
    by = defaultdict(lambda: [0, 0])
    for e in d["per_episode"]:
        by[e["object"]][0] += e["success"]
        by[e["object"]][1] += 1
    head = {k: (round(d[k], 4) if isinstance(d[k], float) else d[k])
            for k in ("success_rate", "mean_final_flow_m", "mean_steps", "falls", "unreachable", "wall_s") if k in d}
    print(path, head, [round(x, 3) for x in d["ci95"]])
    if "multi" in d["task"]:
        print("   ", dict(by))
