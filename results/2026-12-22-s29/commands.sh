#!/usr/bin/env bash
# Session 29's runs, as they were run (from the repository root, after `make setup`).
set -euo pipefail
lm=.venv/bin/legmanip
# Hindsight relabelling, 2 goals a step from the same or later steps (runs/mpr_her was stopped at 2800 steps, runs/mpr_her_far at 2600)
OMP_NUM_THREADS=1 $lm train --task multi-push-random --method ours --fidelity full --steps 4000 --buffer-size 12000 \
  --learning-starts 100 --n-envs 2 --seed 31 --out runs/mpr_her --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt \
  --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 \
  --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5 --relabel-goals 2
OMP_NUM_THREADS=1 $lm train --task box-flip-push --method ours --fidelity full --steps 3000 --buffer-size 9000 \
  --learning-starts 100 --n-envs 2 --seed 32 --out runs/flip_her --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/box-flip-push__ours.pt \
  --prior low-push --prior-fraction 0.25 --prior-bc-weight 1.0 --prior-margin-weight 1.0 --tip-shield \
  --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --relabel-goals 2
# Only goals at least 8 cm away (the task's goals are 10-20 cm), one a step
OMP_NUM_THREADS=1 $lm train --task multi-push-random --method ours --fidelity full --steps 4000 --buffer-size 8000 \
  --learning-starts 100 --n-envs 2 --seed 33 --out runs/mpr_her_far --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt \
  --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 \
  --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5 --relabel-goals 1 \
  --relabel-min-flow 0.08
# Screens (seed 1, 40 episodes, full fidelity, MuJoCo, acting as the task's bundled policy acts), e.g.
OUT=runs/screens tools/screen_full.sh multi-push-fixed her2000 runs/mpr_her/policies/policy_0002000.pt
OUT=runs/screens tools/screen_full.sh multi-push-fixed bundled
OUT=runs/screens tools/screen_full.sh box-flip-push her2000 runs/flip_her/policies/policy_0002000.pt
# TD errors of a run's critic, real against relabelled transitions
.venv/bin/python results/2026-12-22-s29/her/td_errors.py runs/mpr_her
