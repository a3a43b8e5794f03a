#!/bin/sh
# The new box-push-random policy on both multi tasks (held-out objects), seed 1, with its standoff:
#   results/2026-12-21-s25/box-on-multi/screen.sh
here=$(dirname "$0")
for task in multi-push-fixed multi-push-random; do
  ACTING="--executor contact_standoff_m=0.023" OUT=$here tools/screen_full.sh $task new_box_policy \
    integration/src/legmanip/checkpoints/box-push-random__ours.pt &
done
wait
