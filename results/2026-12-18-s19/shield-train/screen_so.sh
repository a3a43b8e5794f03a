#!/bin/sh
# Screens a checkpoint of the standoff continuation (runs/shield_so) on the 40 proxy episodes of seed 0, acting as
# it was trained: tip shield, crouch 5 cm, contact standoff 2.3 cm.
# usage: results/2026-12-18-s19/shield-train/screen_so.sh STEPS
set -e
steps=$(printf "%07d" "$1")
out=results/2026-12-18-s19/shield-train/shield_so_${steps}_proxy40.json
.venv/bin/legmanip eval --task box-flip-push --method ours --fidelity proxy --episodes 40 --seed 0 \
  --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --tip-shield \
  --checkpoint runs/shield_so/policies/policy_$steps.pt --json --out $out > /dev/null
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(sys.argv[1], d['success_rate'], d['unreachable'], round(d['mean_final_flow_m'],4))" $out
