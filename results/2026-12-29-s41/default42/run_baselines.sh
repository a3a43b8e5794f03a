#!/bin/bash
# The rest of the MuJoCo comparison under legmanip 0.1.42's default (walks facing the goal), seed 0: planning, flow
# and random-location on box-push-fixed, box-flip-push and both multi tasks (flow and random-location act with
# box-push-random's policies, as session 40's rows of those cells, results/2026-12-28-s40/approach/baselines/).
# Two at a time; resumable:
#   bash results/2026-12-29-s41/default42/run_baselines.sh
set -euo pipefail
out=results/2026-12-29-s41/default42/evals
mkdir -p $out
export OMP_NUM_THREADS=1
ckpt=integration/src/legmanip/checkpoints
{
  for task in box-flip-push multi-push-random multi-push-fixed box-push-fixed; do
    echo "$out/d42_${task}__planning__mujoco --task $task --method planning"
    for method in flow random-location; do
      echo "$out/d42_${task}__${method}__mujoco --task $task --method $method --checkpoint $ckpt/box-push-random__$method.pt"
    done
  done
} | xargs -P 2 -L 1 bash -c 'path=$0; [ -f $path.json ] && exit 0; .venv/bin/legmanip eval --json --episodes 40 "$@" --out $path.json > $path.log 2>&1'
