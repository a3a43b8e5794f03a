"""Summarises step_trace_pose.py's output over the reachable steps: how far the object slid, how much of that went
toward the goal, and how far it turned, against the push commanded; split by whether the episode was won.
  python results/2026-12-24-s32/trace/summarise_pose.py TRACE.jsonl
"""

import collections
import json
import sys

import numpy as np

rows = [json.loads(line) for line in open(sys.argv[1])]
episodes = collections.defaultdict(list)
for row in rows:
    episodes[row["episode"]].append(row)
won = {i for i, steps in episodes.items() if steps[-1]["success"]}
print(f"{len(episodes)} episodes, {len(won)} won; {len(rows)} steps, {sum(r['unreachable'] for r in rows)} unreachable")
for label, keep in (("won", lambda r: r["episode"] in won), ("lost", lambda r: r["episode"] not in won),
                    ("all", lambda r: True)):
    steps = [r for r in rows if keep(r) and not r["unreachable"]]
    if not steps:
        continue
    push = np.array([r["push_len_cm"] for r in steps])
    slid = np.array([r["slid_cm"] for r in steps])
    toward = np.array([r["toward_goal_cm"] for r in steps])
    yaw = np.abs([r["yaw_deg"] for r in steps])
    tilt = np.array([r["tilt_deg"] for r in steps])
    gain = np.array([r["flow_before_cm"] - r["flow_after_cm"] for r in steps])
    print(f"{label}: {len(steps)} reachable steps; median push {np.median(push):.1f} cm, slid {np.median(slid):.1f} cm, "
          f"toward the goal {np.median(toward):.1f} cm; |yaw| median {np.median(yaw):.0f} deg, "
          f"> 20 deg in {np.mean(yaw > 20):.0%}, > 60 deg in {np.mean(yaw > 60):.0%}; tilt > 10 deg in "
          f"{np.mean(tilt > 10):.0%}; flow falls by {np.median(gain):.1f} cm (median), rises in {np.mean(gain < 0):.0%}")
by_object = collections.defaultdict(list)
for r in rows:
    if not r["unreachable"]:
        by_object[r["object"]].append(abs(r["yaw_deg"]))
print("median |yaw| per object (deg):", ", ".join(f"{k} {np.median(v):.0f} ({len(v)})" for k, v in sorted(by_object.items())))
