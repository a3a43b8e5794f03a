#!/usr/bin/env bash
# Seeds 3 and 4: the bundled multi policy with and without the push line (1.5 cm), two screens at a time.
set -euo pipefail
L=results/2026-12-24-s32/push-line
for seed in 3 4; do
  for t in multi-push-fixed multi-push-random; do
    SEED=$seed OUT=$L ACTING="--executor contact_standoff_m=0.023" tools/screen_full.sh $t bundled &
    SEED=$seed OUT=$L PROBE=$L/push_line.py MAX_OFFSET_M=0.015 ACTING="--executor contact_standoff_m=0.023" \
      tools/screen_full.sh $t line15 &
    wait
  done
done
