#!/bin/sh
# Regenerates the full table: session 27's inputs (results/2026-12-22-s27/report/command.sh) with its tracker rows
# (legmanip 0.1.26) replaced by the shipped tracker's (legmanip 0.1.28: tracking/, seed 0, MuJoCo and PyBullet).
# Camera rows are labelled "(pose: SOURCE)" and stay out of the coverage table and the plot, so those are unchanged.
set -e
inputs=$(results/2026-12-21-s22/report/inputs.sh | grep -v '^results/2026-12-21-s22/full/multi-push-')
r=results/2026-12-21-s25/recheck
s27=results/2026-12-22-s27/registration
s28=results/2026-12-22-s28/tracking
.venv/bin/legmanip report $inputs results/2026-12-21-s24/full/*.json results/2026-12-21-s25/full/*.json \
  $r/box-push-random__planning__mujoco.json $r/box-push-random__ours__right.json \
  $r/box-push-random__ours-left-leg__right.json results/2026-12-18-s19/standoff/bpr_planning_full40_standoff0.023.json \
  $s27/*_ours_reg_*.json $s28/*_ours_tracking_*_seed0_full40.json \
  --out "${OUT:-results/2026-12-22-s28/report}"
