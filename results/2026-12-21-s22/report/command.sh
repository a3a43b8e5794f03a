#!/bin/sh
# Regenerates this report from its inputs (inputs.sh lists them and says which and why).
set -e
.venv/bin/legmanip report $(results/2026-12-21-s22/report/inputs.sh) --out "${OUT:-results/2026-12-21-s22/report}"
