#!/bin/sh
# The rows behind the targets marked met, measured again with today's code (legctl 0.1.7, legmanip 0.1.22+) and the
# bundled policies, on the report's episodes (seed 0, 40, full fidelity), two evals at a time:
#   results/2026-12-21-s25/recheck/command.sh
# Their report rows were measured in sessions 3 and 5 (legctl <= 0.1.3).
here=$(dirname "$0")
ev() { name=$1; shift; OMP_NUM_THREADS=1 .venv/bin/legmanip eval --episodes 40 --seed 0 --fidelity full --json "$@" --out "$here/$name.json" > /dev/null; }
ev box-push-random__ours__mujoco --task box-push-random --method ours --sim mujoco &
ev box-push-fixed__ours__mujoco --task box-push-fixed --method ours --sim mujoco &
wait
ev box-push-random__ours__pybullet --task box-push-random --method ours --sim pybullet &
ev box-push-random__planning__mujoco --task box-push-random --method planning --sim mujoco &
wait
ev box-push-random__ours__right --task box-push-random --method ours --sim mujoco --lateral-offset -0.2 -0.1 &
ev box-push-random__ours-left-leg__right --task box-push-random --method ours-left-leg --sim mujoco --lateral-offset -0.2 -0.1 &
wait
