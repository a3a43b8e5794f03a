#!/bin/sh
# Screens a checkpoint of the standoff box-push run on the 40 proxy episodes of seed 0 (standoff 2.3 cm).
# usage: [TAG=_name] [RUN=runs/bpr_so] results/2026-12-18-s20/bpr-so/screen.sh STEPS [extra eval flags]
set -e
steps=$(printf "%07d" "$1"); shift
run=${RUN:-runs/bpr_so}
out=results/2026-12-18-s20/bpr-so/$(basename $run)_${steps}${TAG}_proxy40.json
.venv/bin/legmanip eval --task box-push-random --method ours --fidelity proxy --episodes 40 --seed 0 \
  --executor contact_standoff_m=0.023 --checkpoint $run/policies/policy_$steps.pt "$@" --json --out $out > /dev/null
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(sys.argv[1], d['success_rate'], d['unreachable'], round(d['mean_final_flow_m'],4), d['mean_steps'])" $out
