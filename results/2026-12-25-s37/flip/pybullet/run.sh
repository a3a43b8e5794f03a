#!/usr/bin/env bash
# PyBullet, box-flip-push, 40 episodes: the bundled flip policy and the same with the shipped flip ranker
# (`--rerank bundled`, its card's caution 0), both run today, for each seed given; the two arms of a seed in parallel.
set -euo pipefail
cd "$(dirname "$0")/../../../.."
export OMP_NUM_THREADS=1
R=results/2026-12-25-s37/flip/pybullet
for s in "$@"; do
  legmanip eval --task box-flip-push --method ours --sim pybullet --episodes 40 --seed $s --json \
    --out $R/bundled_seed$s.json > $R/bundled_seed$s.log 2>&1 &
  legmanip eval --task box-flip-push --method ours --sim pybullet --episodes 40 --seed $s --rerank bundled --json \
    --out $R/rerank_seed$s.json > $R/rerank_seed$s.log 2>&1 &
  wait
done
