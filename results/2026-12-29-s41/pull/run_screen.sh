#!/bin/bash
# Screen of the pull guard on seeds no earlier session chose anything on: box-flip-push seeds 12-13 (11: the flip
# probe's run) and multi-push-random seeds 10-12, the default acting path (walking closer with the push-reach test,
# the bundled rankers) against the same with pull_guard:PullGuard plugged in (its ranker named, since a plugged-in
# constraint turns the default ranker off); two at a time:
#   bash results/2026-12-29-s41/pull/run_screen.sh
set -euo pipefail
out=results/2026-12-29-s41/pull/evals
mkdir -p $out
export OMP_NUM_THREADS=1 PYTHONPATH=results/2026-12-29-s41/pull
{
  for seed in 12 13; do echo "default_box-flip-push_seed$seed --task box-flip-push --seed $seed"; done
  for seed in 10 11 12; do echo "default_multi-push-random_seed$seed --task multi-push-random --seed $seed"; done
  for seed in 11 12 13; do echo "guard_box-flip-push_seed$seed --task box-flip-push --seed $seed --rerank bundled --map-constraint pull_guard:PullGuard"; done
  for seed in 10 11 12; do echo "guard_multi-push-random_seed$seed --task multi-push-random --seed $seed --rerank bundled --map-constraint pull_guard:PullGuard"; done
} | xargs -P 2 -L 1 bash -c 'name=$0; .venv/bin/legmanip eval --method ours --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
