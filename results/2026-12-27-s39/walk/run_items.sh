#!/bin/bash
# The issue's other seed-0 rows with --walk-closer (and, for the two baselines whose only rows predate legctl 0.1.4,
# without it too), two at a time (run from the repo root):
#   bash results/2026-12-27-s39/walk/run_items.sh
set -euo pipefail
out=results/2026-12-27-s39/walk/items
mkdir -p $out
export OMP_NUM_THREADS=1
cat <<'LIST' | xargs -P 2 -L 1 bash -c 'name=$0; .venv/bin/legmanip eval --seed 0 --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
wc_box-push-random__ours__pybullet --task box-push-random --method ours --sim pybullet --walk-closer
wc_box-push-fixed__ours__mujoco --task box-push-fixed --method ours --walk-closer
wc_box-push-random__ours__right --task box-push-random --method ours --lateral-offset -0.2 -0.1 --walk-closer
wc_box-push-random__ours-left-leg__right --task box-push-random --method ours-left-leg --lateral-offset -0.2 -0.1 --walk-closer
wc_box-push-random__random-location__mujoco --task box-push-random --method random-location --walk-closer
box-push-random__random-location__mujoco --task box-push-random --method random-location
wc_box-push-random__flow__mujoco --task box-push-random --method flow --walk-closer
box-push-random__flow__mujoco --task box-push-random --method flow
LIST
