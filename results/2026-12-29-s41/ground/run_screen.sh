#!/bin/bash
# The ground clamp (ground_clamp.py) on seed 0, 40 episodes, eval's default acting path (legmanip 0.1.41: walking
# closer with the push-reach test at full fidelity): the left-leg-only ablation and ours with the object offset right,
# and ours on the five tasks. Their unclamped runs: session 40's files (pair.py names them). One at a time; resumable
# (a cell whose JSON exists is skipped):
#   bash results/2026-12-29-s41/ground/run_screen.sh
# Only the first cell ran: it rejected the clamp (ground/pairs.txt), and the rest was stopped, not run.
set -euo pipefail
out=results/2026-12-29-s41/ground/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  echo "gc_left_right_seed0 --task box-push-random --method ours-left-leg --lateral-offset -0.2 -0.1"
  echo "gc_ours_right_seed0 --task box-push-random --method ours --lateral-offset -0.2 -0.1"
  for task in box-flip-push multi-push-random multi-push-fixed box-push-random box-push-fixed; do
    echo "gc_${task}_seed0 --task $task --method ours"
  done
} | xargs -P 1 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/python results/2026-12-29-s41/ground/ground_clamp.py --seed 0 --episodes 40 --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
