#!/bin/bash
# The paper's baselines on the other four tasks in MuJoCo, seed 0, walking closer with the push-reach test (as
# run_items.sh), so that `legmanip report --walking` has the whole MuJoCo comparison; two at a time:
#   bash results/2026-12-28-s40/approach/run_baselines.sh
set -euo pipefail
out=results/2026-12-28-s40/approach/baselines
mkdir -p $out
export OMP_NUM_THREADS=1
ckpt=integration/src/legmanip/checkpoints
for task in box-flip-push multi-push-random multi-push-fixed box-push-fixed; do
  echo "wr_${task}__planning__mujoco --task $task --method planning"
  for method in flow random-location; do  # no such policy ships for these tasks: box-push-random's, as in the report
    echo "wr_${task}__${method}__mujoco --task $task --method $method --checkpoint $ckpt/box-push-random__$method.pt"
  done
done | xargs -P 2 -L 1 bash -c 'name=$0; .venv/bin/legmanip eval --seed 0 --json --walk-closer --executor push_reach_m=0.01 "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
