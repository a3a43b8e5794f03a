#!/bin/sh
# Screens a flip policy at full fidelity on the 40 seed-1 box-flip-push episodes (seed 0 is kept for the report),
# with the bundled flip policy's acts_with (tip shield, 5 cm reach crouch, 2.3 cm standoff):
#   results/2026-12-21-s23/flip-ft/screen_full.sh NAME [PT]   (no PT: the bundled policy)
set -e
here=$(dirname "$0")
ckpt=${2:+--checkpoint $2}
OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task box-flip-push --method ours --sim mujoco --fidelity full --episodes 40 \
  --seed 1 --json --tip-shield --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 $ckpt \
  --out "$here/${1}_box-flip-push_seed1_full40.json" > /dev/null
