#!/bin/sh
# Screens a multi policy at full fidelity on the 40 seed-1 episodes of a multi task (seed 0 is kept for the report),
# with the multi policy's acts_with (contact standoff 2.3 cm):
#   TASK=multi-push-fixed [OUT=DIR] results/2026-12-21-s23/short-ft/screen_full.sh NAME [PT]   (no PT: the bundled
#   policy; the JSON goes to OUT, default this folder)
set -e
here=${OUT:-$(dirname "$0")}
task=${TASK:-multi-push-fixed}
ckpt=${2:+--checkpoint $2}
OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task "$task" --method ours --sim mujoco --fidelity full --episodes 40 \
  --seed 1 --json --executor contact_standoff_m=0.023 $ckpt --out "$here/${1}_${task}_seed1_full40.json" > /dev/null
