#!/bin/bash
# The low-contact constraint (low_contact.py) on multi-push-fixed seeds 13-14, where no ranker acts by default, so
# that the constraint is the only change; the default path on the same episodes (default_*). Two at a time;
# resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-30-s44/low/run_screen.sh
set -euo pipefail
out=results/2026-12-30-s44/low/evals
mkdir -p $out
export OMP_NUM_THREADS=1 PYTHONPATH=results/2026-12-30-s44/low
{
  for seed in 13 14; do
    echo "low40_multi-push-fixed_seed$seed --task multi-push-fixed --seed $seed --map-constraint low_contact:LowContact"
    echo "default_multi-push-fixed_seed$seed --task multi-push-fixed --seed $seed"
  done
} | xargs -P 2 -L 1 bash -c 'name=$0; [ -f '$out'/$name.json ] && exit 0; .venv/bin/legmanip eval --method ours --episodes 40 --progress --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
