#!/bin/sh
# Screens a checkpoint of runs/mpr_crouch on 40 proxy episodes (held-out objects) with the executor it was trained
# with (contact standoff 2.3 cm, reach crouch 5 cm).
# usage: [TASK=multi-push-fixed] [SEED=0] [RUN=runs/mpr_crouch] results/2026-12-19-s21/mpr-crouch/screen.sh STEPS|PT [extra eval flags]
# STEPS picks RUN/policies/policy_STEPS.pt; a path to a .pt screens that file.
set -e
case "$1" in *.pt) pt=$1; name=$(basename "$1" .pt) ;; *) pt=${RUN:-runs/mpr_crouch}/policies/policy_$(printf "%07d" "$1").pt; name=$(basename ${RUN:-runs/mpr_crouch})_$(printf "%07d" "$1") ;; esac
shift
task=${TASK:-multi-push-fixed}
seed=${SEED:-0}
out=results/2026-12-19-s21/mpr-crouch/${name}_${task}_seed${seed}_proxy40.json
OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task $task --method ours --fidelity proxy --episodes 40 --seed $seed \
  --executor contact_standoff_m=0.023 --executor reach_crouch_m=0.05 --checkpoint $pt "$@" --json --out $out > /dev/null
python3 - $out <<'PY'
import json, sys
from collections import defaultdict
d = json.load(open(sys.argv[1])); by = defaultdict(lambda: [0, 0])
for e in d["per_episode"]:
    by[e["object"]][0] += e["success"]; by[e["object"]][1] += 1
print(sys.argv[1], d["success_rate"], d["unreachable"], round(d["mean_final_flow_m"], 4), dict(by))
PY
