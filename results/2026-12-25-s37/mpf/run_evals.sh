#!/usr/bin/env bash
# The bundled multi ranker at another caution: `legmanip eval --rerank bundled --rerank-caution C` on both multi
# tasks (held-out objects, 40 episodes), for each seed given, two at a time.
# Usage: run_evals.sh CAUTION SEED [SEED ...]; writes evals/c{CAUTION}_{task}_seed{SEED}.json/.log
set -euo pipefail
cd "$(dirname "$0")/../../.."
export OMP_NUM_THREADS=1
caution=$1; shift
R=results/2026-12-25-s37/mpf/evals
mkdir -p $R
for s in "$@"; do
  for t in multi-push-fixed multi-push-random; do
    legmanip eval --task $t --method ours --episodes 40 --seed $s --rerank bundled --rerank-caution $caution --json \
      --out $R/c${caution}_${t}_seed$s.json > $R/c${caution}_${t}_seed$s.log 2>&1 &
  done
  wait
done
