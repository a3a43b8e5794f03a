#!/usr/bin/env bash
# The tracker of legmanip 0.1.27 / ptreg 0.1.6 from the camera alone, seed 0 (the report's episodes; each file pairs
# with the bundled policy's row with the simulator's pose, and with session 27's tracker row: ../summ.py).
# Run from the repository root; each eval about 4 min beside one other.
set -euo pipefail
d=results/2026-12-22-s28/tracking
run() {  # TASK SHORT SIM
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task "$1" --method ours --sim "$3" --fidelity full --episodes 40 \
    --seed 0 --pose-source tracking --json --out "$d/$2_ours_tracking_${3}_seed0_full40.json"
}
run "$@"
