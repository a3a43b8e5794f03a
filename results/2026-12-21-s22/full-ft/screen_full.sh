#!/bin/sh
# Screens a policy at full fidelity on the 40 seed-1 episodes of a multi task (seed 0 is kept for the report), with
# the 2.3 cm standoff, into OUT (default this folder):
#   TASK=multi-push-fixed [OUT=DIR] results/2026-12-21-s22/full-ft/screen_full.sh NAME [PT]   (no PT: the bundled policy)
ACTING="--executor contact_standoff_m=0.023" OUT=${OUT:-$(dirname "$0")} \
  exec tools/screen_full.sh "${TASK:-multi-push-fixed}" "$@"
