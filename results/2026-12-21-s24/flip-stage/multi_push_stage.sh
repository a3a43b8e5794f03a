#!/bin/sh
# The shipped flip policy flips (start phase policy-flip), then the bundled multi policy pushes, full fidelity, with
# the flip policy's executor settings (crouch 5 cm, standoff 2.3 cm), with and without the tip shield; MODE=flip-policy:
# the flip policy itself pushes (its acting settings), the comparison on the same flips. The start phase flips with the
# task's own executor (EnvConfig.start_phase), not the flip policy's settings.
#   [SEED=1] [MODE=flip-policy] results/2026-12-21-s24/flip-stage/multi_push_stage.sh
here=$(dirname "$0"); seed=${SEED:-1}
ck=integration/src/legmanip/checkpoints
push=$ck/multi-push-random__ours.pt
[ "${MODE:-}" = flip-policy ] && push=$ck/box-flip-push__ours.pt
run() {
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task box-flip-push --method ours --sim mujoco --fidelity full \
    --episodes 40 --seed "$seed" --json --checkpoint $push --start-phase policy-flip \
    --start-checkpoint $ck/box-flip-push__ours.pt --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 \
    "$@" > /dev/null
}
if [ "${MODE:-}" = flip-policy ]; then
  run --tip-shield --out "$here/flippolicy_shielded_after_flip_seed${seed}_full40.json"
  exit
fi
run --out "$here/multi_after_flip_seed${seed}_full40.json" &
run --tip-shield --out "$here/multi_shielded_after_flip_seed${seed}_full40.json" &
wait
