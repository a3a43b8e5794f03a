#!/usr/bin/env bash
# The tracker with the visible-chamfer fit measure, as a probe (run from the repository root).
# Usage: results/2026-12-22-s28/visible/run.sh TASK SHORT [SEED]
set -euo pipefail
d=results/2026-12-22-s28/visible
seed=${3:-0}
FIT=${FIT:-visible-chamfer} OMP_NUM_THREADS=1 .venv/bin/python $d/probe.py eval --task "$1" --method ours --sim mujoco \
  --fidelity full --episodes ${EPISODES:-40} --seed "$seed" --pose-source tracking --json \
  --out "$d/$2_ours_tracking_${FIT:-visible-chamfer}_seed${seed}_full${EPISODES:-40}.json"
