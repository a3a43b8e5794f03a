#!/usr/bin/env bash
# Seed 1 (a second set of 40 starts) for box-push-random and multi-push-random, per-frame registration against
# tracking (legmanip 0.1.26; its *_tracking2prior_* files ran at 3cb2954, legmanip 0.1.25); read against the shipped
# policies' seed-1 rows with the simulator's pose (summ.py).
set -euo pipefail
d=results/2026-12-22-s27/registration
[ $# -gt 0 ] || set -- box-push-random:bpr multi-push-random:mpr
for t in "$@"; do
  for pose in registration:multi-rpmnet+icp:reg_multi-rpmnet+icp tracking:tracking; do
    OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task "${t%%:*}" --method ours --sim mujoco --fidelity full \
      --episodes 40 --seed 1 --pose-source "${pose%:*}" --json \
      --out "$d/${t##*:}_ours_${pose##*:}_seed1_full40.json" > /dev/null &
  done
  wait
done
