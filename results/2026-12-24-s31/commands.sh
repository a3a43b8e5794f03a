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
OMP_NUM_THREADS=1 .venv/bin/python results/2026-12-24-s31/reachmap/nominal_agreement.py box-flip-push 8 1 0.01 \
  > results/2026-12-24-s31/reachmap/agreement_flip_s1_8ep_1cm.jsonl
# Screens (full fidelity, MuJoCo, 40 episodes). The `m` names act under the run's mask (legmanip eval --reach-mask);
# mask1200 acts as the bundled policy acts, without it.
OUT=$S SEED=1 tools/screen_full.sh multi-push-fixed mask1200 runs/mpr_mask/policies/policy_0001200.pt
for n in 1200 2000; do
  OUT=$S SEED=1 ACTING="--executor contact_standoff_m=0.023 --reach-mask runs/mpr_mask/reach_grid.npz" \
    tools/screen_full.sh multi-push-fixed mask${n}m runs/mpr_mask/policies/policy_000${n}.pt
  OUT=$S SEED=1 ACTING="--executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --tip-shield --reach-mask runs/flip_mask/reach_grid.npz" \
    tools/screen_full.sh box-flip-push mask${n}m runs/flip_mask/policies/policy_000${n}.pt
done
for s in 2 0; do OUT=$S SEED=$s ACTING="--executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --tip-shield --reach-mask runs/flip_mask/reach_grid.npz" \
  tools/screen_full.sh box-flip-push mask1200m runs/flip_mask/policies/policy_0001200.pt; done
# The bundled policies acting under a mask (test time only)
OUT=$S SEED=1 ACTING="--executor contact_standoff_m=0.023 --reach-mask runs/mpr_mask/reach_grid.npz" \
  tools/screen_full.sh multi-push-fixed bundledm
OUT=$S SEED=1 ACTING="--executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --tip-shield --reach-mask runs/flip_mask/reach_grid.npz" \
  tools/screen_full.sh box-flip-push bundledm
# Step by step: the bundled multi policy's 40 seed-1 multi-push-random episodes
OMP_NUM_THREADS=1 .venv/bin/python results/2026-12-24-s31/trace/step_trace.py multi-push-random 40 1 \
  > results/2026-12-24-s31/trace/mpr_bundled_seed1.jsonl
# Summaries: .venv/bin/python tools/summarise_screens.py results/2026-12-24-s31/screens
