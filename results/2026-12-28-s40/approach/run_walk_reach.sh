#!/bin/bash
# Walking closer with the push-reach test (--walk-closer --executor push_reach_m=0.01; legmanip 0.1.40, legctl
# 0.1.11), MuJoCo full fidelity, 40 episodes a seed; each line of the queue is "TASK METHOD SEED", two at a time.
# Run from the repo root with .venv built:  bash results/2026-12-28-s40/approach/run_walk_reach.sh QUEUE_FILE
set -euo pipefail
out=results/2026-12-28-s40/approach/evals
mkdir -p "$out"
export OMP_NUM_THREADS=1
xargs -P 2 -L 1 bash -c \
  '.venv/bin/legmanip eval --task $0 --method $1 --seed $2 --walk-closer --executor push_reach_m=0.01 --json --out '"$out"'/wr_$0_$1_seed$2.json > '"$out"'/wr_$0_$1_seed$2.log 2>&1' < "$1"
