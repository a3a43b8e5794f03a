"""Prints, for each episode of a flip_trace.py log, the first frame whose pick is over 1 cm (mean flow) off the
truth: whether a flip was expected, the truth's tilt and turn, and the truth-nearest candidate against the pick.

Usage: python first_wrong.py TRACE.jsonl [EVAL.json]  (with EVAL.json, also whether the episode was won)
"""

import json
import sys

episodes, episode = [], None
for line in open(sys.argv[1]):
    frame = json.loads(line)
    if frame["start"]:
        episode = []
        episodes.append(episode)
    episode.append(frame)
won = [e["success"] for e in json.load(open(sys.argv[2]))["per_episode"]] if len(sys.argv) > 2 else None
for k, frames in enumerate(episodes):
    wrong = [(i, f) for i, f in enumerate(frames) if not f["start"] and f["chosen_error_m"] > 0.01]
    if not wrong:
        continue
    i, f = wrong[0]
    candidates = f["candidates"]
    near = min(candidates, key=lambda c: c[0])
    pick = min((c for c in candidates if c[2] != float("inf")), key=lambda c: (c[2], c[1]))
    print(f"episode {k}{'' if won is None else (' won' if won[k] else ' lost')}, frame {i}: flip expected"
          f" {f['flip_expected']}, tilt {f['true_tilt_deg']:.0f}, turn {f['true_turn_deg']:.0f}, pick off"
          f" {100 * f['chosen_error_m']:.1f} cm | nearest {100 * near[0]:.1f} cm, Chamfer {1000 * near[1]:.1f} mm,"
          f" score {near[2]:.1f}, index {near[3]} | pick Chamfer {1000 * pick[1]:.1f} mm, score {pick[2]:.1f},"
          f" index {pick[3]}; {len(wrong)} of {len(frames) - 1} frames wrong")
