#!/bin/bash
# The walking comparison's missing PyBullet cells, seed 0, full fidelity, walking closer with the push-reach test
# (session 40's mode): ours on box-push-fixed and multi-push-fixed, and the paper's three baselines on all five
# tasks (flow and random-location act with box-push-random's policies, as in the report's earlier rows); two at a time:
#   bash results/2026-12-29-s41/pybullet/run_pybullet.sh
set -euo pipefail
# Resumable: a cell whose JSON exists is skipped. The first 12 cells ran under legmanip 0.1.41 (its walks keep the
# heading); the last 5, after the session restart, under 0.1.42 with --walk-heading keep, the same walk.
out=results/2026-12-29-s41/pybullet/evals
mkdir -p $out
export OMP_NUM_THREADS=1
ckpt=integration/src/legmanip/checkpoints
{
  for task in box-push-fixed multi-push-fixed; do
    echo "wr_${task}__ours__pybullet --task $task --method ours"
  done
  for task in box-push-random box-push-fixed box-flip-push multi-push-random multi-push-fixed; do
    echo "wr_${task}__planning__pybullet --task $task --method planning"
    for method in flow random-location; do
      echo "wr_${task}__${method}__pybullet --task $task --method $method --checkpoint $ckpt/box-push-random__$method.pt"
    done
  done
} | xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --sim pybullet --seed 0 --json --walk-closer --walk-heading keep --executor push_reach_m=0.01 "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
