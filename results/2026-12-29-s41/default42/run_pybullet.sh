#!/bin/bash
# legmanip 0.1.42's default in PyBullet (ours, full fidelity) on the seeds of session 40's PyBullet walking runs:
# box-flip-push seeds 0-2, multi-push-random seeds 0-1. Two at a time; resumable:
#   bash results/2026-12-29-s41/default42/run_pybullet.sh
set -euo pipefail
out=results/2026-12-29-s41/default42/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  for seed in 0 1 2; do echo "$out/d42_box-flip-push__ours__pybullet_seed$seed --task box-flip-push --seed $seed"; done
  for seed in 0 1; do echo "$out/d42_multi-push-random__ours__pybullet_seed$seed --task multi-push-random --seed $seed"; done
} | xargs -P 2 -L 1 bash -c 'path=$0; [ -f $path.json ] && exit 0; .venv/bin/legmanip eval --json --episodes 40 --method ours --sim pybullet "$@" --out $path.json > $path.log 2>&1'
