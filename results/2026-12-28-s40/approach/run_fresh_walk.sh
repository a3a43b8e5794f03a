#!/bin/bash
# multi-push-random seeds 5-9 walking closer without the push-reach test (session 39's mode), to pair with
# fresh/wr10_* on the same episodes. MuJoCo full fidelity, 40 episodes a seed, two at a time.
#   bash results/2026-12-28-s40/approach/run_fresh_walk.sh
set -euo pipefail
out=results/2026-12-28-s40/approach/fresh
mkdir -p $out
export OMP_NUM_THREADS=1
printf '%s\n' 5 6 7 8 9 | xargs -P 2 -I{} bash -c \
  '.venv/bin/legmanip eval --task multi-push-random --method ours --seed {} --walk-closer --json --out '$out'/wc_seed{}.json > '$out'/wc_seed{}.log 2>&1'
