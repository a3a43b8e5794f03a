"""The lost episodes of flip_probe.py's log (box-flip-push, seed 0, legmanip 0.1.42's default: walks facing the
goal), step by step: leg, rotation error to the goal (deg), tilt (deg), flow (cm), the object's base-frame xy (m), the
push (m); and the walks. Then every logged step's flow change by the object's distance from the base.

    python results/2026-12-29-s41/flip42/failures.py > results/2026-12-29-s41/flip42/failures.txt
"""
import json
from collections import defaultdict
from pathlib import Path

HERE = Path(__file__).resolve().parent
lines = (HERE / "probe_flip_seed0.log").read_text().splitlines()
result = json.loads((HERE / "probe_flip_seed0.json").read_text())

# Split the log into episodes: each starts at step 1
episodes, current = [], []
for line in lines:
    kind, _, body = line.partition(" ")
    if kind not in ("STEP", "WALK"):
        continue
    record = json.loads(body)
    if kind == "STEP" and record["step"] == 1 and current:
        episodes.append(current)
        current = []
    current.append((kind, record))
episodes.append(current)

for i, (trace, outcome) in enumerate(zip(episodes, result["per_episode"], strict=True)):
    if outcome["success"]:
        continue
    print(f"episode {i}: {outcome['object']}, final flow {100 * outcome['final_flow_m']:.1f} cm, "
          f"walks {outcome['walks']}")
    for kind, r in trace:
        b = r["before"]
        if kind == "WALK":
            print(f"  walk after step {r['steps_so_far']}: object {b['object_base'][:2]} -> "
                  f"{r['after']['object_base'][:2]}")
            continue
        a = r["after"]
        print(f"  step {r['step']} {r['leg']}: error {b['goal_error_deg']} -> {a['goal_error_deg']}, tilt "
              f"{b['tilt_deg']} -> {a['tilt_deg']}, flow {b['flow_cm']} -> {a['flow_cm']}, object "
              f"{b['object_base'][:2]} -> {a['object_base'][:2]}, push {r['push']}")

by_distance = defaultdict(list)
for trace in episodes:
    for kind, r in trace:
        if kind == "STEP":
            x, y = r["before"]["object_base"][:2]
            by_distance[int(100 * (x * x + y * y) ** 0.5) // 4 * 4].append(r["after"]["flow_cm"] - r["before"]["flow_cm"])
print("flow change by the object's distance from the base:")
for cm, changes in sorted(by_distance.items()):
    print(f"  {cm}-{cm + 4} cm: {len(changes)} steps, mean {sum(changes) / len(changes):+.2f} cm, "
          f"{sum(c > 0 for c in changes)} worse, {sum(abs(c) < 0.3 for c in changes)} moved the flow < 3 mm")
