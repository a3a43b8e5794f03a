#!/bin/sh
# Regenerates this report: session 19's inputs, without session 9's two PyBullet multi rows of the old multi policy
# (run with --checkpoint on the bundled file, whose name now belongs to the session-20 policy), plus session 20's rows.
set -e
inputs=""
for dir in results/2026-12-13-s3 results/2026-12-14-s4 results/2026-12-14-s5 results/2026-12-16-s6 results/2026-12-16-s7 \
    results/2026-12-16-s9 results/2026-12-16-s11 results/2026-12-16-s12 results/2026-12-16-s13; do
  for f in $dir/*.json; do
    case $f in results/2026-12-16-s9/multi-push-*__ours__pybullet.json) ;; *) inputs="$inputs $f" ;; esac
  done
done
.venv/bin/legmanip report $inputs results/2026-12-17-s16/flip-run/flip_lowpush_3200_full40.json \
  results/2026-12-17-s17/crouch/planning_full40_crouch5.json results/2026-12-18-s19/full/*.json \
  results/2026-12-18-s20/full/*.json --out results/2026-12-18-s20/report
