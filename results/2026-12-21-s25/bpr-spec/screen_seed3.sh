#!/bin/sh
# A third screen seed (3) on box-push-random for the box policy (as it ships: no standoff), the multi policy and
# runs/bpr_spec's 800-step policy (both with the standoff), two evals at a time:
#   results/2026-12-21-s25/bpr-spec/screen_seed3.sh DIR
here=$(dirname "$0"); dir=$1
SEED=3 ACTING="" OUT=$here tools/screen_full.sh box-push-random box_policy &
SEED=3 ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh box-push-random multi_policy \
  integration/src/legmanip/checkpoints/multi-push-random__ours.pt &
wait
SEED=3 ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh box-push-random bpr_spec_800 \
  "$dir/policy_0000800.pt" &
SEED=2 ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh box-push-random bpr_spec_1200 \
  "$dir/policy_0001200.pt" &
wait
