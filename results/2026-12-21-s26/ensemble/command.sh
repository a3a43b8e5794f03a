#!/bin/sh
# The critic-ensemble screens of BENCHMARKS.md, session 26 (run from the repository root; needs runs/mpr_long).
set -e
d=results/2026-12-21-s26/ensemble
export PROBE=$d/ensemble.py OUT=$d
export ENSEMBLE=integration/src/legmanip/checkpoints/multi-push-random__ours.pt,runs/mpr_long/policies/policy_0002000.pt,runs/mpr_long/policies/policy_0002400.pt
for t in multi-push-fixed multi-push-random; do tools/screen_full.sh $t e3; done
