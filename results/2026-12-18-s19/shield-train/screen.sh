#!/bin/sh
# Screens a checkpoint of the shield run on the 40 proxy episodes of seed 0 (crouch 5 cm, under the tip shield).
# usage: [TAG=_name] results/2026-12-18-s19/shield-train/screen.sh STEPS [extra eval flags]
set -e
steps=$(printf "%07d" "$1"); shift
.venv/bin/legmanip eval --task box-flip-push --method ours --fidelity proxy --episodes 40 --seed 0 \
  --executor reach_crouch_m=0.05 --tip-shield --checkpoint runs/shield/policies/policy_$steps.pt "$@" --json \
  --out results/2026-12-18-s19/shield-train/shield_${steps}${TAG}_proxy40.json > /dev/null
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(sys.argv[1], d['success_rate'], d['unreachable'], round(d['mean_final_flow_m'],4), d['tip_shield'])" results/2026-12-18-s19/shield-train/shield_${steps}${TAG}_proxy40.json
