#!/bin/bash
# The rest of run_confirm.sh's flip cells (seeds 3-10; seed 2 was running when that script was stopped), after
# box-push-fixed lost under re-centring. Two at a time; resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-30-s44/recentre/run_confirm_flip.sh
set -euo pipefail
out=results/2026-12-30-s44/recentre/evals
export OMP_NUM_THREADS=1
for seed in 3 4 5 6 7 8 9 10; do echo "rc10_box-flip-push_seed$seed --task box-flip-push --seed $seed"; done |
  xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --method ours --episodes 40 --progress --json --recentre-m 0.10 "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
