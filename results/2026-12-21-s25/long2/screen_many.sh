#!/bin/sh
# Screens runs/mpr_long2 policies on both multi tasks, seed 1 (SEED= to change), two evals at a time, acting as the
# bundled multi policy does (contact standoff 2.3 cm): results/2026-12-21-s25/long2/screen_many.sh DIR STEP...
here=$(dirname "$0"); dir=$1; shift
for step in "$@"; do
  pt=$dir/policy_$(printf %07d "$step").pt
  ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh multi-push-fixed "mpr_long2_$step" "$pt" &
  ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh multi-push-random "mpr_long2_$step" "$pt" &
  wait
done
