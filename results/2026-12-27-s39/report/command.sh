#!/bin/sh
# Regenerates the full table: session 38's inputs (results/2026-12-26-s38/report/command.sh, run with OUT set) plus
# session 39's seed-0 rows: every `--walk-closer` run (labelled "(walks closer)"; the report keeps them out of the
# comparison and the plot, legmanip 0.1.39) and today's runs of random-location and flow on box-push-random without
# walking (legmanip 0.1.39's code; they enter the comparison as the newest rows of those cells).
set -e
w=results/2026-12-27-s39/walk
sed 's|--out "${OUT:-results/2026-12-26-s38/report}"|'"$w"'/wc_flip_seed0.json $EXTRA --out "$OUT"|' \
  results/2026-12-26-s38/report/command.sh > /tmp/s39_report.sh
EXTRA="$w/evals/wc_box-flip-push_pybullet_seed0.json $w/evals/wc_multi-push-random_seed0.json \
  $w/evals/wc_multi-push-fixed_seed0.json $w/evals/wc_box-push-random_ours_seed0.json \
  $w/evals/wc_box-push-random_planning_seed0.json $w/evals/wc_multi-push-random_pybullet_seed0.json $w/items/*.json" \
OUT=results/2026-12-27-s39/report sh /tmp/s39_report.sh
