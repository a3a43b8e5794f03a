#!/bin/sh
# Regenerates the full table with legmanip 0.1.42's report, whose comparison (coverage, plotted rows, plot) keeps
# the rows that walked closer, eval's default acting path at full fidelity since 0.1.41: session 40's inputs
# (results/2026-12-28-s40/report/command.sh) plus session 41's PyBullet rows in that mode (pybullet/evals/: ours on
# box-push-fixed and multi-push-fixed, the three baselines on all five tasks) and 0.1.42's seed-0 rows, which walk
# facing the goal (default42/evals/d42_*; the newest version's row is plotted where a cell has several, and of
# rows of one version the first given, so 0.1.42's go before the PyBullet cells that 0.1.42 ran keeping the
# heading). report/held/ is the comparison of the rows that held their place (`legmanip report --no-walking`), the
# default comparison up to 0.1.40.
# Extra input files may be given as arguments.
set -e
w=results/2026-12-27-s39/walk
a=results/2026-12-28-s40/approach
sed 's|--out "${OUT:-results/2026-12-26-s38/report}"|$EXTRA --out "$OUT"|' \
  results/2026-12-26-s38/report/command.sh > /tmp/s41_report.sh
export EXTRA="$w/wc_flip_seed0.json $w/evals/wc_box-flip-push_pybullet_seed0.json $w/evals/wc_multi-push-random_seed0.json \
  $w/evals/wc_multi-push-fixed_seed0.json $w/evals/wc_box-push-random_ours_seed0.json \
  $w/evals/wc_box-push-random_planning_seed0.json $w/evals/wc_multi-push-random_pybullet_seed0.json $w/items/*.json \
  $(ls $a/evals/wr_*seed0.json) $(ls $a/items/*.json) $(ls $a/baselines/*.json) \
  $(ls results/2026-12-29-s41/default42/evals/d42_*.json | grep -v '_seed[1-9]') \
  $(ls results/2026-12-29-s41/pybullet/evals/*.json) $*"
OUT=results/2026-12-29-s41/report sh /tmp/s41_report.sh
sed 's|--out "$OUT"|--no-walking --out "$OUT"|' /tmp/s41_report.sh > /tmp/s41_report_held.sh
OUT=results/2026-12-29-s41/report/held sh /tmp/s41_report_held.sh
