#!/bin/bash
# The approach probe with the push-reach test (legmanip ExecutorConfig.push_reach_m = 0.01, legctl 0.1.11), seed 0,
# MuJoCo full fidelity, 40 episodes: the same four tasks as run_probe.sh, two at a time.
cd /work/main && source .venv/bin/activate
export OMP_NUM_THREADS=1
D=results/2026-12-28-s40/approach
printf '%s\n' multi-push-random box-flip-push multi-push-fixed box-push-random | xargs -P 2 -I{} bash -c \
  "python $D/approach_probe.py --task {} --method ours --episodes 40 --seed 0 --executor push_reach_m=0.01 --json --out $D/reach10_{}_seed0.json 2> $D/reach10_{}_seed0.log"
