#!/bin/bash
# The approach probe on the default acting path, seed 0, MuJoCo full fidelity, 40 episodes: two tasks at a time.
cd /work/main && source .venv/bin/activate
export OMP_NUM_THREADS=1
D=results/2026-12-28-s40/approach
printf '%s\n' multi-push-random box-flip-push multi-push-fixed box-push-random | xargs -P 2 -I{} bash -c \
  "python $D/approach_probe.py --task {} --method ours --episodes 40 --seed 0 --json --out $D/probe_{}_seed0.json 2> $D/probe_{}_seed0.log"
