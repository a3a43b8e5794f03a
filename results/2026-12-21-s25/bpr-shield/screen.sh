#!/bin/sh
# The new box-push-random policy under the tip shield (level pushes low on the object only; on this task the goal
# face is always up, so it holds from the first step), seeds 1-3: results/2026-12-21-s25/bpr-shield/screen.sh
here=$(dirname "$0")
for seed in 1 2 3; do
  SEED=$seed ACTING="--executor contact_standoff_m=0.023 --tip-shield" OUT=$here tools/screen_full.sh box-push-random \
    new_box_policy_shield &
  [ $seed = 2 ] && wait
done
wait
