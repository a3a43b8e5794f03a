#!/bin/sh
# The bundled multi policy's rows (seed 0, full fidelity, 40 episodes, with its acts_with), two at a time:
#   results/2026-12-21-s24/full/command.sh
here=$(dirname "$0")
row() {
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task "$1" --method ours --sim "$2" --fidelity full --episodes 40 \
    --seed 0 --json --out "$here/$1__ours__$2__full.json" > /dev/null
}
row multi-push-fixed mujoco & row multi-push-random mujoco & wait
row multi-push-fixed pybullet & row multi-push-random pybullet & wait
