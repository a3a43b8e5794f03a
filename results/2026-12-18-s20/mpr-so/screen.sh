#!/bin/sh
# Screens a checkpoint of the standoff multi-object run on 40 proxy episodes of seed 0 (held-out objects, standoff 2.3 cm).
# usage: [TASK=multi-push-fixed] [RUN=runs/mpr_so] results/2026-12-18-s20/mpr-so/screen.sh STEPS [extra eval flags]
set -e
steps=$(printf "%07d" "$1"); shift
task=${TASK:-multi-push-fixed}
run=${RUN:-runs/mpr_so}
out=results/2026-12-18-s20/mpr-so/$(basename $run)_${steps}_${task}_proxy40.json
.venv/bin/legmanip eval --task $task --method ours --fidelity proxy --episodes 40 --seed 0 \
  --executor contact_standoff_m=0.023 --checkpoint $run/policies/policy_$steps.pt "$@" --json --out $out > /dev/null
python3 - $out <<'PY'
import json, sys
from collections import defaultdict
d = json.load(open(sys.argv[1])); by = defaultdict(lambda: [0, 0])
for e in d["per_episode"]:
    by[e["object"]][0] += e["success"]; by[e["object"]][1] += 1
print(sys.argv[1], d["success_rate"], d["unreachable"], round(d["mean_final_flow_m"], 4), dict(by))
PY
