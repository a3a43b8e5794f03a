#!/bin/sh
# Seeds 2 and 3 on box-push-random for runs/bpr_spec policies, with the standoff, two evals at a time:
#   results/2026-12-21-s25/bpr-spec/screen_seeds23.sh DIR STEP...
here=$(dirname "$0"); dir=$1; shift
for step in "$@"; do
  pt=$dir/policy_$(printf %07d "$step").pt
  for seed in 2 3; do
    SEED=$seed ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh box-push-random \
      "bpr_spec_$step" "$pt" &
  done
  wait
done
