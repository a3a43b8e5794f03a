#!/bin/sh
# Seed 3 on both multi tasks for the bundled multi policy and runs/mpr_cycle's 1000-step policy, with the standoff,
# two evals at a time: results/2026-12-21-s25/cycle/screen_seed3.sh
here=$(dirname "$0")
for pair in "bundled_multi integration/src/legmanip/checkpoints/multi-push-random__ours.pt" \
    "mpr_cycle_1000 runs/mpr_cycle/policies/policy_0001000.pt"; do
  set -- $pair
  for task in multi-push-fixed multi-push-random; do
    SEED=3 ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh $task "$1" "$2" &
  done
  wait
done
