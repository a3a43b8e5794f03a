#!/bin/sh
# The bundled multi policy (session 24's) on box-push-random, full fidelity, with its standoff, seeds 1 and 2:
#   results/2026-12-21-s24/box/multi_on_box.sh
here=$(dirname "$0")
for seed in 1 2; do
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task box-push-random --method ours --sim mujoco --fidelity full \
    --episodes 40 --seed $seed --json --executor contact_standoff_m=0.023 \
    --checkpoint integration/src/legmanip/checkpoints/multi-push-random__ours.pt \
    --out "$here/multi_policy_bpr_seed${seed}_full40.json" > /dev/null &
done
wait
