#!/bin/sh
# Regenerates this report: session 24's inputs (results/2026-12-21-s24/report/command.sh), plus session 25's bundled
# rows (full/) and the rechecked rows of policies that still ship under the name they ran with (recheck/: planning,
# the lateral and left-leg ablation policies). The recheck rows of the session-2 box policy ran through
# box-push-random__ours, which now names the session-25 policy, so they stay out (BENCHMARKS.md, "Session 25").
# Session 19's planning row with the standoff joins: the new box policy acts with the standoff, so it is the planner's
# like-for-like row.
set -e
inputs=$(results/2026-12-21-s22/report/inputs.sh | grep -v '^results/2026-12-21-s22/full/multi-push-')
r=results/2026-12-21-s25/recheck
.venv/bin/legmanip report $inputs results/2026-12-21-s24/full/*.json results/2026-12-21-s25/full/*.json \
  $r/box-push-random__planning__mujoco.json $r/box-push-random__ours__right.json \
  $r/box-push-random__ours-left-leg__right.json results/2026-12-18-s19/standoff/bpr_planning_full40_standoff0.023.json \
  --out "${OUT:-results/2026-12-21-s25/report}"
