#!/usr/bin/env bash
# Session 31's runs, as they were run (from the repository root, after `make setup`).
set -euo pipefail
lm=.venv/bin/legmanip
S=results/2026-12-24-s31/screens
# Is reach a function of the observation? The true test against one nominal stand and the 1 cm grid
OMP_NUM_THREADS=1 .venv/bin/python results/2026-12-24-s31/reachmap/nominal_agreement.py multi-push-fixed 8 1 0.01 \
  > results/2026-12-24-s31/reachmap/agreement_mpf_s1_8ep_1cm.jsonl
# The reach mask (legmanip 0.1.31 --reach-mask, 1 cm cells), each fine-tune from the bundled policy, trained as that
# policy was, plus the mask (run in parallel)
OMP_NUM_THREADS=1 $lm train --task multi-push-random --method ours --fidelity full --steps 4000 --buffer-size 4000 \
  --learning-starts 100 --n-envs 2 --seed 51 --out runs/mpr_mask --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt \
  --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 \
  --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5 --reach-mask
OMP_NUM_THREADS=1 $lm train --task box-flip-push --method ours --fidelity full --steps 4000 --buffer-size 4000 \
  --learning-starts 100 --n-envs 2 --seed 52 --out runs/flip_mask --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/box-flip-push__ours.pt \
  --prior low-push --prior-fraction 0.25 --prior-bc-weight 1.0 --prior-margin-weight 1.0 --tip-shield \
  --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --reach-mask
