#!/bin/bash
# Re-centring walks (`legmanip eval --recentre-m M`: walk closer before a push where the object lies more than M
# from its nominal place) against 0.1.42's default on the same episodes, on seeds no earlier session chose
# anything on: box-flip-push 14-15, multi-push-random 13. Two at a time; resumable (a cell whose JSON exists is
# skipped):
#   bash results/2026-12-30-s44/recentre/run_screen.sh
set -euo pipefail
out=results/2026-12-30-s44/recentre/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  for seed in 14 15; do
    echo "rc06_box-flip-push_seed$seed --task box-flip-push --seed $seed --recentre-m 0.06"
    echo "default_box-flip-push_seed$seed --task box-flip-push --seed $seed"
  done
  for seed in 14 15; do echo "rc10_box-flip-push_seed$seed --task box-flip-push --seed $seed --recentre-m 0.10"; done
  echo "rc06_multi-push-random_seed13 --task multi-push-random --seed 13 --recentre-m 0.06"
  echo "default_multi-push-random_seed13 --task multi-push-random --seed 13"
} | xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --method ours --episodes 40 --progress --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
