#!/bin/bash
# `--recentre-m 0.10` (the screen's pick, seeds 14-15) on the seeds legmanip 0.1.42's default was measured on
# (results/2026-12-29-s41/default42/evals/d42_*: the same episodes, the same code path without re-centring), and
# multi-push-random seed 13 beside the screen's default run. Box-push-fixed seed 0 lost 7 episodes net under it, so
# the multi cells of seeds 2-4 were stopped (seeds 0, 1 and 13 unchanged) and the flip's seeds 1-10 ran on; the
# rest of the list is as it ran (the multi cells of seeds 2-4 never finished). Two at a time; resumable (a cell whose JSON exists is
# skipped):
#   bash results/2026-12-30-s44/recentre/run_confirm.sh
set -euo pipefail
out=results/2026-12-30-s44/recentre/evals
mkdir -p $out
export OMP_NUM_THREADS=1
{
  echo "rc10_box-flip-push_seed0 --task box-flip-push --seed 0"
  echo "rc10_multi-push-fixed_seed0 --task multi-push-fixed --seed 0"
  echo "rc10_multi-push-random_seed0 --task multi-push-random --seed 0"
  echo "rc10_box-push-random_seed0 --task box-push-random --seed 0"
  echo "rc10_multi-push-random_seed13 --task multi-push-random --seed 13"
  echo "rc10_box-push-fixed_seed0 --task box-push-fixed --seed 0"
  for seed in 1 2 3 4; do
    for task in box-flip-push multi-push-fixed multi-push-random; do echo "rc10_${task}_seed$seed --task $task --seed $seed"; done
  done
  for seed in 5 6 7 8 9 10; do echo "rc10_box-flip-push_seed$seed --task box-flip-push --seed $seed"; done
} | xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --method ours --episodes 40 --progress --json --recentre-m 0.10 "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
