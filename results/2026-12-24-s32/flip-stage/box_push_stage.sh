#!/bin/sh
# The bundled flip policy flips (start phase policy-flip, with the task's own executor), then the bundled
# box-push-random policy pushes under the tip shield, full fidelity, with the flip policy's executor settings (crouch
# 5 cm, standoff 2.3 cm), at the paper's foot stiffness and at 900 N/m. Session 24's multi_push_stage.sh, for the box
# policy; its flip-policy row (the flip policy itself pushing, shielded) won 20 of 40 on seed 1.
#   [SEED=1] [BOX_ONLY=1] results/2026-12-24-s32/flip-stage/box_push_stage.sh   (BOX_ONLY: the 450 N/m row only)
here=$(dirname "$0"); seed=${SEED:-1}
ck=integration/src/legmanip/checkpoints
run() {
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task box-flip-push --method ours --sim mujoco --fidelity full \
    --episodes 40 --seed "$seed" --json --checkpoint $ck/box-push-random__ours.pt --start-phase policy-flip \
    --start-checkpoint $ck/box-flip-push__ours.pt --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 \
    --tip-shield "$@" > /dev/null
}
run --out "$here/box_shielded_after_flip_seed${seed}_full40.json" &
[ "${BOX_ONLY:-}" = 1 ] && wait && exit
run --executor manipulation_kp_n_per_m=900 --out "$here/box_shielded_kp900_after_flip_seed${seed}_full40.json" &
wait
