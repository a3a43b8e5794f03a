#!/bin/bash
# Two more re-centring distances on the screen's seeds (box-flip-push 14-15), beside 0.06 and 0.10
# (run_screen.sh). Two at a time; resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-30-s44/recentre/run_thresholds.sh
set -euo pipefail
out=results/2026-12-30-s44/recentre/evals
export OMP_NUM_THREADS=1
for m in 08 13; do
  for seed in 14 15; do echo "rc${m}_box-flip-push_seed$seed --task box-flip-push --seed $seed --recentre-m 0.$m"; done
done | xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --method ours --episodes 40 --progress --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
