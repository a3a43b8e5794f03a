#!/bin/bash
# multi-push-random on seeds no run of this mode has used (5-9), MuJoCo full fidelity, 40 episodes a seed, two at
# a time: the default acting path (no walks), walking with push_reach_m=0.01 and with 0.02.
#   bash results/2026-12-28-s40/approach/run_fresh.sh
set -euo pipefail
out=results/2026-12-28-s40/approach/fresh
mkdir -p $out
export OMP_NUM_THREADS=1
for seed in 5 6 7 8 9; do
  echo "base_seed$seed --seed $seed"
  echo "wr10_seed$seed --seed $seed --walk-closer --executor push_reach_m=0.01"
  echo "wr20_seed$seed --seed $seed --walk-closer --executor push_reach_m=0.02"
done | xargs -P 2 -L 1 bash -c 'name=$0; .venv/bin/legmanip eval --task multi-push-random --method ours --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
