"""Prints each eval file under a folder (default runs/screens): successes, mean final flow, unreachable contacts;
with --pair A.json B.json, the episodes one wins and the other loses."""
import json
import sys
from pathlib import Path


def load(path):
    return json.loads(Path(path).read_text())


if len(sys.argv) > 1 and sys.argv[1] == "--pair":
    a, b = (load(p)["per_episode"] for p in sys.argv[2:4])
    only_a = [e["index"] for e, f in zip(a, b, strict=True) if e["success"] and not f["success"]]
    only_b = [f["index"] for e, f in zip(a, b, strict=True) if f["success"] and not e["success"]]
    print(f"won by the first only: {only_a}\nwon by the second only: {only_b}")
    sys.exit()
for path in sorted(Path(sys.argv[1] if len(sys.argv) > 1 else "runs/screens").glob("*.json")):
    d = load(path)
    print(f"{path.name:60s} {round(d['success_rate'] * d['episodes']):3d}/{d['episodes']}  "
          f"flow {d['mean_final_flow_m'] * 100:.1f} cm  unreachable {d['unreachable']}  falls {d['falls']}")
