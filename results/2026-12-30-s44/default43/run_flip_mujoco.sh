#!/bin/bash
# Ours on box-flip-push in MuJoCo, seed 0, at legmanip 0.1.43's defaults (no flag: the flip policy's record
# re-centres), the report's row; it should give the episodes of recentre/evals/rc10_box-flip-push_seed0 (run with
# --recentre-m 0.10 given). Resumable:
#   bash results/2026-12-30-s44/default43/run_flip_mujoco.sh
set -euo pipefail
out=results/2026-12-30-s44/default43/evals
export OMP_NUM_THREADS=1
path=$out/d43_box-flip-push__ours__mujoco
[ -f $path.json ] || .venv/bin/legmanip eval --json --episodes 40 --progress --task box-flip-push --method ours \
  --out $path.json > $path.log 2>&1
