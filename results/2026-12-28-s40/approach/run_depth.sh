#!/bin/bash
# Screen of the push-reach depth: walking closer with --executor push_reach_m=0.02 (against 0.01 in evals/),
# multi-push-random seeds 0-4 and box-flip-push seeds 0-2, MuJoCo full fidelity, 40 episodes, two at a time.
#   bash results/2026-12-28-s40/approach/run_depth.sh
set -euo pipefail
out=results/2026-12-28-s40/approach/depth
mkdir -p $out
export OMP_NUM_THREADS=1
printf '%s\n' "multi-push-random 0" "multi-push-random 1" "multi-push-random 2" "multi-push-random 3" \
  "multi-push-random 4" "box-flip-push 0" "box-flip-push 1" "box-flip-push 2" | xargs -P 2 -L 1 bash -c \
  '.venv/bin/legmanip eval --task $0 --method ours --seed $1 --walk-closer --executor push_reach_m=0.02 --json --out '$out'/wr20_$0_ours_seed$1.json > '$out'/wr20_$0_ours_seed$1.log 2>&1'
