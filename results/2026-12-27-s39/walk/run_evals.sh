#!/bin/bash
# Walk-closer evals: TASK, then seeds; two at a time. Run from the repo root with .venv built.
#   bash results/2026-12-27-s39/walk/run_evals.sh box-flip-push 1 2 3
set -euo pipefail
task=$1; shift
out=results/2026-12-27-s39/walk/evals
mkdir -p "$out"
export OMP_NUM_THREADS=1
printf '%s\n' "$@" | xargs -P 2 -I{} bash -c \
  ".venv/bin/legmanip eval --task $task --method ours --seed {} --walk-closer --json --out $out/wc_${task}_seed{}.json > $out/wc_${task}_seed{}.log 2>&1"
