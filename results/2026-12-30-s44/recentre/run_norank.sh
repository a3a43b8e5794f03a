#!/bin/bash
# Does the flip ranker (fitted to episodes without re-centring) still help under re-centring? 0.1.43's default flip
# path with `--rerank none` on the screen's seeds (box-flip-push 14-15), against rc10_* (the same path with the
# ranker). Two at a time; resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-30-s44/recentre/run_norank.sh
set -euo pipefail
out=results/2026-12-30-s44/recentre/evals
export OMP_NUM_THREADS=1
for seed in 14 15; do echo "rc10norank_box-flip-push_seed$seed --task box-flip-push --seed $seed --rerank none"; done |
  xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --method ours --episodes 40 --progress --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
