#!/usr/bin/env bash
# Runs `legmanip eval` on box-flip-push for the given (name, ranker-or-"none", seed) triples, two at a time.
# Usage: [RERANK_FLAGS="--rerank-pairs 9"] run_evals.sh NAME RANKER SEED [NAME RANKER SEED ...];
# writes evals/NAME_seedSEED.json/.log
set -euo pipefail
cd "$(dirname "$0")/../../.."
export OMP_NUM_THREADS=1
R=results/2026-12-26-s38/flip/evals
mkdir -p $R
run() {
  local name=$1 ranker=$2 seed=$3 extra=()
  if [ "$ranker" != none ]; then extra=(--rerank "$ranker" --rerank-caution 0 ${RERANK_FLAGS:-}); fi
  .venv/bin/legmanip eval --task box-flip-push --method ours --episodes 40 --seed "$seed" "${extra[@]}" --json \
    --out $R/${name}_seed$seed.json > $R/${name}_seed$seed.log 2>&1
}
jobs=()
while [ $# -ge 3 ]; do jobs+=("$1 $2 $3"); shift 3; done
for ((i = 0; i < ${#jobs[@]}; i += 2)); do
  run ${jobs[i]} &
  if [ $((i + 1)) -lt ${#jobs[@]} ]; then run ${jobs[i + 1]} & fi
  wait
done
