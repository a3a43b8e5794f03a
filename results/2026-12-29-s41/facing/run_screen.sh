#!/bin/bash
# The goal-facing walk (goal_facing_walk.py) on the pull screen's seeds (box-flip-push 11-13, multi-push-random
# 10-12), the default acting path otherwise; their runs without it: the flip probe's and the pull screen's default
# files (pair.py). Two at a time; resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-29-s41/facing/run_screen.sh
set -euo pipefail
out=results/2026-12-29-s41/facing/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  for seed in 11 12 13; do echo "gf_box-flip-push_seed$seed --task box-flip-push --seed $seed"; done
  for seed in 10 11 12; do echo "gf_multi-push-random_seed$seed --task multi-push-random --seed $seed"; done
} | xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/python results/2026-12-29-s41/facing/goal_facing_walk.py --method ours --episodes 40 --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
