#!/bin/sh
# Screens a flip policy at full fidelity on the 40 seed-1 box-flip-push episodes (seed 0 is kept for the report),
# with the bundled flip policy's acts_with of this session (tip shield, 5 cm reach crouch, 2.3 cm standoff), into
# OUT (default this folder): [OUT=DIR] results/2026-12-21-s22/flip-ft/screen_full.sh NAME [PT]   (no PT: the bundled
# policy)
ACTING="--tip-shield --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023" OUT=${OUT:-$(dirname "$0")} \
  exec tools/screen_full.sh box-flip-push "$@"
