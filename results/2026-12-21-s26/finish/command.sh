#!/bin/sh
# The planner-finish screens of BENCHMARKS.md, session 26 (run from the repository root).
set -e
d=results/2026-12-21-s26/finish
export PROBE=$d/finish_hybrid.py OUT=$d
for t in multi-push-fixed multi-push-random; do
  FINISH_M=0.06 tools/screen_full.sh $t f06
  FINISH_M=0.06 FINISH_HEIGHT_M=0.023 tools/screen_full.sh $t f06h23
done
