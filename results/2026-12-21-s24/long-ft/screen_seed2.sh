#!/bin/sh
# Seed-2 tie-break between the runs/mpr_long neighbours that tied on seed 1, and the bundled policy, on both
# multi tasks, two evals at a time: results/2026-12-21-s24/long-ft/screen_seed2.sh DIR
here=$(dirname "$0"); dir=$1
for step in 2000 2200 2400 bundled; do
  pt=; [ "$step" = bundled ] || pt=$dir/policy_$(printf %07d "$step").pt
  name=mpr_long_$step; [ "$step" = bundled ] && name=bundled
  SEED=2 OUT=$here tools/screen_full.sh multi-push-fixed "$name" $pt &
  SEED=2 OUT=$here tools/screen_full.sh multi-push-random "$name" $pt &
  wait
done
