#!/bin/sh
# Screens runs/mpr_fine's policies on both multi tasks, seed 1, as training saves them (copies under DIR):
#   results/2026-12-21-s24/fine-ft/screen_as_saved.sh DIR STEP...
here=$(dirname "$0"); dir=$1; shift
for step in "$@"; do
  name=policy_$(printf %07d "$step").pt
  while [ ! -s "runs/mpr_fine/policies/$name" ]; do sleep 20; done
  sleep 5; cp "runs/mpr_fine/policies/$name" "$dir/$name"
  OUT=$here tools/screen_full.sh multi-push-fixed "mpr_fine_$step" "$dir/$name" &
  OUT=$here tools/screen_full.sh multi-push-random "mpr_fine_$step" "$dir/$name" &
  wait
done
