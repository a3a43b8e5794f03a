#!/usr/bin/env bash
# PyBullet, box-flip-push, 40 episodes: the flip policy with the 10-member ensemble (flip/r1r2/ranker_r1r2.pt,
# caution 0), two seeds at a time; paired with sessions 36-37's runs of the shipped ranker on the same seeds.
# Usage: run.sh SEED [SEED ...]
set -euo pipefail
cd "$(dirname "$0")/../../../.."
export OMP_NUM_THREADS=1
R=results/2026-12-26-s38/flip/pybullet
E=results/2026-12-26-s38/flip/r1r2/ranker_r1r2.pt
run() {
  .venv/bin/legmanip eval --task box-flip-push --method ours --sim pybullet --episodes 40 --seed "$1" --rerank $E \
    --rerank-caution 0 --json --out $R/r1r2_seed$1.json > $R/r1r2_seed$1.log 2>&1
}
seeds=("$@")
for ((i = 0; i < ${#seeds[@]}; i += 2)); do
  run "${seeds[i]}" &
  if [ $((i + 1)) -lt ${#seeds[@]} ]; then run "${seeds[i + 1]}" & fi
  wait
done
