#!/bin/sh
# Screens runs/bpr_spec policies on box-push-random, seed 1 (SEED= to change), as each is saved, acting as the
# bundled multi policy does (contact standoff 2.3 cm): results/2026-12-21-s25/bpr-spec/screen_as_saved.sh DIR STEP...
here=$(dirname "$0"); dir=$1; shift
for step in "$@"; do
  pt=$dir/policy_$(printf %07d "$step").pt
  while [ ! -f "$pt" ]; do sleep 20; done
  sleep 5  # the file is written whole before the next one starts; give the writer a moment
  ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh box-push-random "bpr_spec_$step" "$pt"
done
