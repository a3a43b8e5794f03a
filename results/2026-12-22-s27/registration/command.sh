#!/usr/bin/env bash
# The camera-only evals of session 27 (run from the repository root; each about 4-6 min beside one other).
# The bundled policies act with their records' acts_with; the seed-0 episodes are the report's, so each file pairs
# with the bundled policy's ground-truth row (summ.py).
set -euo pipefail
d=results/2026-12-22-s27/registration
run() {  # TASK SHORT POSE_SOURCE NAME
  OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task "$1" --method ours --sim mujoco --fidelity full --episodes 40 \
    --seed 0 --pose-source "$3" --json --out "$d/$2_ours_$4_seed0_full40.json"
}
# The paper's registration: every frame registered on its own to the full scan at the goal (legmanip 0.1.24 code)
run box-push-random bpr registration:multi-rpmnet+icp reg_multi-rpmnet+icp
run box-push-random bpr registration:multi-icp+icp reg_multi-icp+icp
for t in multi-push-random:mpr multi-push-fixed:mpf box-flip-push:flip; do
  run "${t%%:*}" "${t##*:}" registration:multi-rpmnet+icp reg_multi-rpmnet+icp
done
# Tracking, legmanip 0.1.26 as shipped (two priors, the last estimate and the goal, and the push's turn direction)
for t in box-push-random:bpr multi-push-random:mpr multi-push-fixed:mpf box-flip-push:flip; do
  run "${t%%:*}" "${t##*:}" tracking tracking
done
# The *_tracking1prior_* files: the same command at commit 1d1b84e (one prior, the last estimate), renamed; the
# *_tracking2prior_* files at 3cb2954 (legmanip 0.1.25: the last estimate and the goal), renamed.
# The torque_* files: torque_probe.py (the push's turn direction as a probe, on 0.1.25):
#   python results/2026-12-22-s27/registration/torque_probe.py eval ... --pose-source tracking
# The trackprobe_* files: track_probe.py, that tracker as a probe before it went into the library
#   (python results/2026-12-22-s27/registration/track_probe.py eval ... --pose-source registration:multi-rpmnet+icp);
#   their pose_source field says registration, as the probe patched RegistrationPose.
# The box policy in PyBullet with tracking (the MuJoCo-trained policy, unchanged: sim-to-sim from the camera)
OMP_NUM_THREADS=1 .venv/bin/legmanip eval --task box-push-random --method ours --sim pybullet --fidelity full \
  --episodes 40 --seed 0 --pose-source tracking --json --out "$d/bpr_ours_tracking_pybullet_seed0_full40.json"
