#!/bin/sh
# The motion-search screens of BENCHMARKS.md, session 26 (run from the repository root).
set -e
d=results/2026-12-21-s26/search
export PROBE=$d/motion_search.py OUT=$d
SEARCH_K=32 SEARCH_SIGMA=0.1 SEARCH_SCORE=q1 tools/screen_full.sh multi-push-fixed k32s10q1
SEARCH_K=32 SEARCH_SIGMA=0.1 SEARCH_SCORE=q1 tools/screen_full.sh box-flip-push k32s10q1
SEARCH_K=16 SEARCH_SIGMA=0.04 SEARCH_SCORE=min tools/screen_full.sh multi-push-fixed k16s04min
SEARCH_K=16 SEARCH_SIGMA=0.04 SEARCH_SCORE=min tools/screen_full.sh box-flip-push k16s04min
