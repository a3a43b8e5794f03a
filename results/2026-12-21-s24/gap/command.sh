#!/bin/sh
# The bundled multi policy in proxy fidelity on the seed-0 episodes of its full-fidelity rows (../full/):
#   results/2026-12-21-s24/gap/command.sh
here=$(dirname "$0")
for task in multi-push-fixed multi-push-random; do
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task $task --method ours --sim mujoco --fidelity proxy --episodes 40 \
    --seed 0 --json --out "$here/${task}__ours__mujoco__proxy.json" > /dev/null
done
