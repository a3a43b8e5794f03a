#!/bin/bash
# The issue's other seed-0 rows with walking closer and the push-reach test (as session 39's walk/run_items.sh,
# plus --executor push_reach_m=0.01), two at a time (run from the repo root):
#   bash results/2026-12-28-s40/approach/run_items.sh
set -euo pipefail
out=results/2026-12-28-s40/approach/items
mkdir -p $out
export OMP_NUM_THREADS=1
cat <<'LIST' | xargs -P 2 -L 1 bash -c 'name=$0; .venv/bin/legmanip eval --seed 0 --json --walk-closer --executor push_reach_m=0.01 "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
wr_box-push-fixed__ours__mujoco --task box-push-fixed --method ours
wr_box-push-random__ours__right --task box-push-random --method ours --lateral-offset -0.2 -0.1
wr_box-push-random__ours-left-leg__right --task box-push-random --method ours-left-leg --lateral-offset -0.2 -0.1
wr_box-push-random__random-location__mujoco --task box-push-random --method random-location
wr_box-push-random__flow__mujoco --task box-push-random --method flow
LIST
