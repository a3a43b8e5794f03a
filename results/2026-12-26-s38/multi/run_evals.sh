#!/usr/bin/env bash
# Runs `legmanip eval` (held-out objects, 40 episodes) with a ranker file at caution 1 (the multi card's) for the
# given (task, seed) pairs, two at a time. Usage: run_evals.sh NAME RANKER TASK SEED [TASK SEED ...];
# writes evals/NAME_TASK_seedSEED.json/.log
set -euo pipefail
cd "$(dirname "$0")/../../.."
export OMP_NUM_THREADS=1
R=results/2026-12-26-s38/multi/evals
mkdir -p $R
name=$1 ranker=$2; shift 2
run() {
  .venv/bin/legmanip eval --task "$1" --method ours --episodes 40 --seed "$2" --rerank "$ranker" --rerank-caution 1 \
    --json --out $R/${name}_$1_seed$2.json > $R/${name}_$1_seed$2.log 2>&1
}
jobs=()
while [ $# -ge 2 ]; do jobs+=("$1 $2"); shift 2; done
for ((i = 0; i < ${#jobs[@]}; i += 2)); do
  run ${jobs[i]} &
  if [ $((i + 1)) -lt ${#jobs[@]} ]; then run ${jobs[i + 1]} & fi
  wait
done
