#!/bin/bash
# legmanip 0.1.42's defaults (walks closer facing the goal, push-reach test), seed 0 unless named, full fidelity:
# first the goal-facing screen's last three cells (run with the package, which replaced the screen's patch, after
# the session restart killed them), then the report's rows (ours on the five tasks; the paper's three baselines
# on box-push-random; ours and ours-left-leg with the object to the right; PyBullet), then flip seeds 1-4.
# Two at a time; resumable (a cell whose JSON exists is skipped):
#   bash results/2026-12-29-s41/default42/run.sh
set -euo pipefail
out=results/2026-12-29-s41/default42/evals
facing=results/2026-12-29-s41/facing/evals
mkdir -p $out
export OMP_NUM_THREADS=1
cat <<LIST | xargs -P 2 -L 1 bash -c 'path=$0; [ -f $path.json ] && exit 0; .venv/bin/legmanip eval --json --episodes 40 "$@" --out $path.json > $path.log 2>&1'
$facing/gf_box-flip-push_seed13 --task box-flip-push --method ours --seed 13
$facing/gf_multi-push-random_seed11 --task multi-push-random --method ours --seed 11
$facing/gf_multi-push-random_seed12 --task multi-push-random --method ours --seed 12
$out/d42_box-flip-push__ours__mujoco --task box-flip-push --method ours
$out/d42_multi-push-random__ours__mujoco --task multi-push-random --method ours
$out/d42_multi-push-fixed__ours__mujoco --task multi-push-fixed --method ours
$out/d42_box-push-random__ours__mujoco --task box-push-random --method ours
$out/d42_box-push-fixed__ours__mujoco --task box-push-fixed --method ours
$out/d42_box-push-random__planning__mujoco --task box-push-random --method planning
$out/d42_box-push-random__flow__mujoco --task box-push-random --method flow
$out/d42_box-push-random__random-location__mujoco --task box-push-random --method random-location
$out/d42_box-push-random__ours__right --task box-push-random --method ours --lateral-offset -0.2 -0.1
$out/d42_box-push-random__ours-left-leg__right --task box-push-random --method ours-left-leg --lateral-offset -0.2 -0.1
$out/d42_box-push-random__ours__pybullet --task box-push-random --method ours --sim pybullet
$out/d42_box-flip-push__ours__mujoco_seed1 --task box-flip-push --method ours --seed 1
$out/d42_box-flip-push__ours__mujoco_seed2 --task box-flip-push --method ours --seed 2
$out/d42_box-flip-push__ours__mujoco_seed3 --task box-flip-push --method ours --seed 3
$out/d42_box-flip-push__ours__mujoco_seed4 --task box-flip-push --method ours --seed 4
LIST
