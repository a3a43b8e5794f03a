#!/usr/bin/env bash
# The target rows not met, measured again on today's code (legmanip 0.1.30): the bundled policies, seed 0, 40
# episodes, full fidelity, MuJoCo; each bundled policy acts with its record's acts_with, as `legmanip eval` does.
set -euo pipefail
out=results/2026-12-22-s30/recheck
for task in box-flip-push multi-push-fixed multi-push-random; do
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task "$task" --method ours --sim mujoco --fidelity full --episodes 40 \
    --seed 0 --json --out "$out/${task}__ours__mujoco__full.json" > /dev/null
done
