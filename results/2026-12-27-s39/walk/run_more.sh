#!/bin/bash
# The walk on the other methods and in PyBullet, seed 0, one at a time (run from the repo root):
# box-push-random ours and planning (the comparison with planning), the flip in PyBullet, and the multi
# tasks' seed 0 with legmanip eval itself (the seed-0 multi files above came from probe.py).
set -euo pipefail
out=results/2026-12-27-s39/walk/evals
export OMP_NUM_THREADS=1
run() { name=$1; shift; .venv/bin/legmanip eval "$@" --seed 0 --walk-closer --json --out $out/$name.json > $out/$name.log 2>&1; }
run wc_box-push-random_ours_seed0 --task box-push-random --method ours
run wc_box-push-random_planning_seed0 --task box-push-random --method planning
run wc_box-flip-push_pybullet_seed0 --task box-flip-push --method ours --sim pybullet
run wc_multi-push-random_seed0 --task multi-push-random --method ours
run wc_multi-push-fixed_seed0 --task multi-push-fixed --method ours
