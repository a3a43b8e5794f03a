#!/bin/sh
# Screens runs/flip_slow's policies on seed 1 as training saves them, one at a time beside the run (copies under
# DIR): results/2026-12-21-s24/flip-ft/screen_as_saved.sh DIR STEP...
here=$(dirname "$0"); dir=$1; shift
for step in "$@"; do
  name=policy_$(printf %07d "$step").pt
  while [ ! -s "runs/flip_slow/policies/$name" ]; do sleep 20; done
  sleep 5; cp "runs/flip_slow/policies/$name" "$dir/$name"
  OUT=$here tools/screen_full.sh box-flip-push "flip_slow_$step" "$dir/$name"
done
