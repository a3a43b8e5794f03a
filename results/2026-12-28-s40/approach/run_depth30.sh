#!/bin/bash
# The depth screen one step further: walking closer with push_reach_m=0.03, multi-push-random seeds 0-9, MuJoCo
# full fidelity, 40 episodes a seed, two at a time.
#   bash results/2026-12-28-s40/approach/run_depth30.sh
set -euo pipefail
out=results/2026-12-28-s40/approach/depth
mkdir -p $out
export OMP_NUM_THREADS=1
printf '%s\n' 0 1 2 3 4 5 6 7 8 9 | xargs -P 2 -I{} bash -c \
  '.venv/bin/legmanip eval --task multi-push-random --method ours --seed {} --walk-closer --executor push_reach_m=0.03 --json --out '$out'/wr30_multi-push-random_ours_seed{}.json > '$out'/wr30_multi-push-random_ours_seed{}.log 2>&1'
