#!/bin/bash
# The PyBullet baselines under legmanip 0.1.42's default (walks facing the goal), seed 0: planning, flow and
# random-location on the five tasks (flow and random-location act with box-push-random's policies, as the report's
# earlier rows of those cells). Two at a time; resumable:
#   bash results/2026-12-29-s41/default42/run_pybullet_baselines.sh
set -euo pipefail
out=results/2026-12-29-s41/default42/evals
mkdir -p $out
export OMP_NUM_THREADS=1
ckpt=integration/src/legmanip/checkpoints
{
  for task in box-push-random box-flip-push multi-push-random multi-push-fixed box-push-fixed; do
    echo "$out/d42_${task}__planning__pybullet --task $task --method planning"
    for method in flow random-location; do
      echo "$out/d42_${task}__${method}__pybullet --task $task --method $method --checkpoint $ckpt/box-push-random__$method.pt"
    done
  done
} | xargs -P 2 -L 1 bash -c 'path=$0; [ -f $path.json ] && exit 0; .venv/bin/legmanip eval --json --episodes 40 --sim pybullet "$@" --out $path.json > $path.log 2>&1'
# Then ours on the two PyBullet cells whose rows walked keeping the heading (legmanip 0.1.40's runs)
for task in multi-push-fixed box-push-fixed; do
  path=$out/d42_${task}__ours__pybullet
  [ -f $path.json ] || .venv/bin/legmanip eval --json --episodes 40 --sim pybullet --task $task --method ours \
    --out $path.json > $path.log 2>&1
done
