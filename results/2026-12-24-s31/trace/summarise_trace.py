"""Summarises step_trace.py's output: each lost episode's steps (flow before > after, push length / distance moved,
cm; U for an unreachable step) and, over the reachable steps, the push commanded against the object's motion.
  python results/2026-12-24-s31/trace/summarise_trace.py TRACE.jsonl
"""

import collections
import json
import sys

import numpy as np
rows=[json.loads(l) for l in open(sys.argv[1])]
eps=collections.defaultdict(list)
for r in rows: eps[r["episode"]].append(r)
won=[e for e in eps.values() if e[-1]["success"]]; lost=[e for e in eps.values() if not e[-1]["success"]]
print(len(eps), "episodes; won", len(won), "lost", len(lost))
def cell(r):
    if r["unreachable"]: return f'{r["flow_before_cm"]:.1f}>U'
    return f'{r["flow_before_cm"]:.1f}>{r["flow_after_cm"]:.1f}({r["push_len_cm"]:.0f}/{r["moved_cm"]:.1f})'
for e in lost:
    print(e[0]["episode"], e[0]["object"], " ".join(cell(r) for r in e))
ok=[r for r in rows if not r["unreachable"]]
pl=np.array([r["push_len_cm"] for r in ok]); mv=np.array([r["moved_cm"] for r in ok])
print("reachable steps", len(ok), "median push", np.median(pl), "median moved", np.median(mv),
      "ratio median", np.median(mv / pl))
gain=np.array([r["flow_before_cm"]-r["flow_after_cm"] for r in ok])
print("median flow reduction", np.median(gain), "share of steps that raise the flow", np.mean(gain<0))
