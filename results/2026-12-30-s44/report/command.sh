#!/bin/sh
# Regenerates the full table with legmanip 0.1.43's report: session 43's inputs (results/2026-12-29-s41/report/
# command.sh) plus 0.1.43's seed-0 rows (default43/evals/d43_*, not the seeds 1-2 of PyBullet's flip), which are the
# newest version in their cells: ours on box-flip-push in MuJoCo and PyBullet (the flip policy re-centres) and on
# box-push-random (its acting path unchanged). report/held/ holds the rows that held their place (--no-walking).
set -e
sed 's|OUT=results/2026-12-29-s41/report|OUT=results/2026-12-30-s44/report|; s|/tmp/s41_report|/tmp/s44_report|g' \
  results/2026-12-29-s41/report/command.sh > /tmp/s44_command.sh
sh /tmp/s44_command.sh $(ls results/2026-12-30-s44/default43/evals/d43_*.json | grep -v '_seed[1-9]')
