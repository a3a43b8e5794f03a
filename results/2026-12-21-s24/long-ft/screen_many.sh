#!/bin/sh
# Screens runs/mpr_long policies (copied to DIR) on both multi tasks, seed 1, two evals at a time:
#   results/2026-12-21-s24/long-ft/screen_many.sh DIR STEP...
here=$(dirname "$0"); dir=$1; shift
for step in "$@"; do
  pt=$dir/policy_$(printf %07d "$step").pt
  TASK=multi-push-fixed OUT=$here results/2026-12-21-s23/short-ft/screen_full.sh "mpr_long_$step" "$pt" &
  TASK=multi-push-random OUT=$here results/2026-12-21-s23/short-ft/screen_full.sh "mpr_long_$step" "$pt" &
  wait
done
