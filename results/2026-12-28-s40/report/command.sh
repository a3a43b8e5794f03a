#!/bin/sh
# Regenerates the full table: session 39's inputs (session 38's, results/2026-12-26-s38/report/command.sh, and
# session 39's walk rows, results/2026-12-27-s39/report/command.sh) plus session 40's seed-0 rows that walk closer
# with the push-reach test (`legmanip eval --walk-closer --executor push_reach_m=0.01`, legmanip 0.1.40: labelled
# "(walks closer) (..., push_reach_m=0.01)"; the report keeps walking rows out of the comparison and the plot; the
# baselines of the other tasks in that mode, approach/baselines/).
# Extra input files may be given as arguments.
set -e
w=results/2026-12-27-s39/walk
a=results/2026-12-28-s40/approach
sed 's|--out "${OUT:-results/2026-12-26-s38/report}"|$EXTRA --out "$OUT"|' \
  results/2026-12-26-s38/report/command.sh > /tmp/s40_report.sh
export EXTRA="$w/wc_flip_seed0.json $w/evals/wc_box-flip-push_pybullet_seed0.json $w/evals/wc_multi-push-random_seed0.json \
  $w/evals/wc_multi-push-fixed_seed0.json $w/evals/wc_box-push-random_ours_seed0.json \
  $w/evals/wc_box-push-random_planning_seed0.json $w/evals/wc_multi-push-random_pybullet_seed0.json $w/items/*.json \
  $(ls $a/evals/wr_*seed0.json) $(ls $a/items/*.json) $(ls $a/baselines/*.json 2>/dev/null) $*"
OUT=results/2026-12-28-s40/report sh /tmp/s40_report.sh
# The same inputs, compared among the rows that walk closer (`legmanip report --walking`, legmanip 0.1.40)
sed 's|--out "$OUT"|--walking --out "$OUT"|' /tmp/s40_report.sh > /tmp/s40_report_walking.sh
OUT=results/2026-12-28-s40/report/walking sh /tmp/s40_report_walking.sh
