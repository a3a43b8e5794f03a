#!/usr/bin/env bash
# The shipped tracker (legmanip 0.1.28, ptreg 0.1.6) from the camera alone: TASK SHORT SIM [SEED, default 0].
# Seed 0 is the report's episodes: each file pairs with the bundled policy's row with the simulator's pose, and with
# session 27's tracker row (../summ.py). Run from the repository root; each eval about 4 min beside one other.
set -euo pipefail
d=results/2026-12-22-s28/tracking
seed=${4:-0}
OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task "$1" --method ours --sim "$3" --fidelity full --episodes 40 \
  --seed "$seed" --pose-source tracking --json --out "$d/$2_ours_tracking_${3}_seed${seed}_full40.json"
