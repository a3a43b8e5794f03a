#!/bin/bash
# A shorter push for the multi policy (`--executor motion_scale_m=M`: the policy's unit motion, 0.12 m by default):
# the probe (failures.txt) shows its losses tipping the object over under full-length pushes. multi-push-random
# seeds 13-14, against the default path on the same episodes (seed 13's: recentre/evals/default_*). Two at a time;
# resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-30-s44/multi/run_motion.sh
set -euo pipefail
out=results/2026-12-30-s44/multi/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  echo "ms08_multi-push-random_seed13 --task multi-push-random --seed 13 --executor motion_scale_m=0.08"
  echo "default_multi-push-random_seed14 --task multi-push-random --seed 14"
  echo "ms08_multi-push-random_seed14 --task multi-push-random --seed 14 --executor motion_scale_m=0.08"
} | xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --method ours --episodes 40 --progress --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
