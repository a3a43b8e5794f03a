#!/bin/sh
# The bundled multi policy (legmanip 0.1.23) on its 27 training objects, seed 1, full fidelity, MuJoCo.
set -e
for t in multi-push-fixed multi-push-random; do
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task $t --method ours --sim mujoco --fidelity full --episodes 40 \
    --seed 1 --split train --json --out results/2026-12-21-s26/split/bundled_${t}_train_seed1_full40.json > /dev/null
done
