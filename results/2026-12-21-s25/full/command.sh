#!/bin/sh
# The bundled box policies' rows (legmanip 0.1.23: box-push-random__ours.pt is runs/bpr_spec's 2000-step policy and
# acts with its record's standoff; box-push-fixed__ours.pt is the session-2 box policy), seed 0, 40 episodes, two
# evals at a time: results/2026-12-21-s25/full/command.sh
here=$(dirname "$0")
ev() { name=$1; shift; OMP_NUM_THREADS=1 .venv/bin/legmanip eval --episodes 40 --seed 0 --json "$@" --out "$here/$name.json" > /dev/null; }
ev box-push-random__ours__mujoco__full --task box-push-random --method ours --sim mujoco --fidelity full &
ev box-push-random__ours__pybullet__full --task box-push-random --method ours --sim pybullet --fidelity full &
wait
ev box-push-fixed__ours__mujoco__full --task box-push-fixed --method ours --sim mujoco --fidelity full &
ev box-push-fixed__ours__pybullet__full --task box-push-fixed --method ours --sim pybullet --fidelity full &
wait
# the proxy-to-full gap of the new policy (same episodes), and the new policy on box-push-fixed (not what ships there)
ev box-push-random__ours__mujoco__proxy --task box-push-random --method ours --sim mujoco --fidelity proxy &
ev new_box_policy_on_box-push-fixed__mujoco__full --task box-push-fixed --method ours --sim mujoco --fidelity full \
  --checkpoint integration/src/legmanip/checkpoints/box-push-random__ours.pt --executor contact_standoff_m=0.023 &
wait
