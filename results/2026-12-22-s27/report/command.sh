#!/bin/sh
# Regenerates the full table: session 25's inputs (results/2026-12-21-s25/report/command.sh) plus session 27's
# camera-pose rows (registration/: the paper's per-frame registration and legmanip 0.1.26's tracking; the probe and
# one- and two-prior files stay out). The camera rows are labelled "(pose: SOURCE)" and stay out of the coverage table and the
# plot, so those are unchanged.
set -e
inputs=$(results/2026-12-21-s22/report/inputs.sh | grep -v '^results/2026-12-21-s22/full/multi-push-')
r=results/2026-12-21-s25/recheck
s27=results/2026-12-22-s27/registration
.venv/bin/legmanip report $inputs results/2026-12-21-s24/full/*.json results/2026-12-21-s25/full/*.json \
  $r/box-push-random__planning__mujoco.json $r/box-push-random__ours__right.json \
  $r/box-push-random__ours-left-leg__right.json results/2026-12-18-s19/standoff/bpr_planning_full40_standoff0.023.json \
  $s27/*_ours_reg_*.json $s27/*_ours_tracking_seed0_full40.json $s27/*_ours_tracking_pybullet_seed0_full40.json \
  --out "${OUT:-results/2026-12-22-s27/report}"
