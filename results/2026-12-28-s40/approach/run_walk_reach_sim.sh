#!/bin/bash
# As run_walk_reach.sh, each queue line "TASK METHOD SEED SIM" (SIM: mujoco or pybullet); two at a time.
#   bash results/2026-12-28-s40/approach/run_walk_reach_sim.sh QUEUE_FILE
set -euo pipefail
out=results/2026-12-28-s40/approach/evals
mkdir -p "$out"
export OMP_NUM_THREADS=1
xargs -P 2 -L 1 bash -c \
  '.venv/bin/legmanip eval --task $0 --method $1 --seed $2 --sim $3 --walk-closer --executor push_reach_m=0.01 --json --out '"$out"'/wr_$0_$1_$3_seed$2.json > '"$out"'/wr_$0_$1_$3_seed$2.log 2>&1' < "$1"
