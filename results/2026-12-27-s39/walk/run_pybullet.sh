#!/bin/bash
# The walk in PyBullet on more of the default path: box-flip-push seeds 1-2 and multi-push-random seeds 0-1, two at a
# time (run from the repo root).
set -euo pipefail
out=results/2026-12-27-s39/walk/evals
export OMP_NUM_THREADS=1
cat <<'LIST' | xargs -P 2 -L 1 bash -c 'name=$0; .venv/bin/legmanip eval --sim pybullet --walk-closer --json "$@" --out '$out'/$name.json > '$out'/$name.log 2>&1'
wc_box-flip-push_pybullet_seed1 --task box-flip-push --method ours --seed 1
wc_multi-push-random_pybullet_seed0 --task multi-push-random --method ours --seed 0
wc_box-flip-push_pybullet_seed2 --task box-flip-push --method ours --seed 2
wc_multi-push-random_pybullet_seed1 --task multi-push-random --method ours --seed 1
LIST
