#!/bin/bash
# legmanip 0.1.43's defaults, where they differ from 0.1.42's: the bundled flip policy re-centres (its record's
# acts_with.recentre_m 0.10). Ours on box-flip-push in PyBullet, seeds 0-2 (against results/2026-12-29-s41/
# default42/evals/d42_box-flip-push__ours__pybullet_seed*); and one cell whose acting path is unchanged, ours on
# box-push-random (MuJoCo, seed 0), to check that its episodes come out as 0.1.42's did. MuJoCo box-flip-push is
# the confirmation's rc10_* (recentre/run_confirm*.sh: the same acting path, with --recentre-m 0.10 given).
# Two at a time; resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-30-s44/default43/run.sh
set -euo pipefail
out=results/2026-12-30-s44/default43/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  echo "$out/d43_box-push-random__ours__mujoco --task box-push-random --method ours"
  for seed in 0 1 2; do
    echo "$out/d43_box-flip-push__ours__pybullet_seed$seed --task box-flip-push --method ours --sim pybullet --seed $seed"
  done
} | xargs -P 2 -L 1 bash -c 'path=$0; [ -f $path.json ] && exit 0; .venv/bin/legmanip eval --json --episodes 40 --progress "$@" --out $path.json > $path.log 2>&1'
