#!/bin/bash
# legmanip 0.1.42's default on more seeds of the tasks whose targets are unmet (ours, MuJoCo, full fidelity; the
# same seeds as session 40's walking runs, results/2026-12-28-s40/approach/evals/): multi-push-random and
# multi-push-fixed seeds 1-4, then box-flip-push seeds 5-10. Two at a time; resumable:
#   bash results/2026-12-29-s41/default42/run_seeds.sh
set -euo pipefail
out=results/2026-12-29-s41/default42/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  for seed in 1 2 3 4; do
    for task in multi-push-random multi-push-fixed; do echo "$out/d42_${task}__ours__mujoco_seed$seed --task $task --seed $seed"; done
  done
  for seed in 5 6 7 8 9 10; do echo "$out/d42_box-flip-push__ours__mujoco_seed$seed --task box-flip-push --seed $seed"; done
} | xargs -P 2 -L 1 bash -c 'path=$0; [ -f $path.json ] && exit 0; .venv/bin/legmanip eval --json --episodes 40 --method ours "$@" --out $path.json > $path.log 2>&1'
