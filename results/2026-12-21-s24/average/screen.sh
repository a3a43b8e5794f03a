#!/bin/sh
# Screens the average of runs/mpr_long's 2000-, 2200- and 2400-step policies (average_policies.py, copies under DIR)
# on both multi tasks, seeds 1 and 2: results/2026-12-21-s24/average/screen.sh DIR
here=$(dirname "$0"); dir=$1
for seed in 1 2; do
  SEED=$seed OUT=$here tools/screen_full.sh multi-push-fixed avg_2000_2400 "$dir/avg_2000_2400.pt" &
  SEED=$seed OUT=$here tools/screen_full.sh multi-push-random avg_2000_2400 "$dir/avg_2000_2400.pt" &
  wait
done
