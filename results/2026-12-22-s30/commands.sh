#!/usr/bin/env bash
# Session 30's runs, as they were run (from the repository root, after `make setup`).
set -euo pipefail
lm=.venv/bin/legmanip
S=results/2026-12-22-s30/screens
# The bundled multi policy acting under the tip shield (level pushes at low contacts) on both multi tasks, seed 1
OUT=$S ACTING="--executor contact_standoff_m=0.023 --tip-shield" tools/screen_full.sh multi-push-fixed shield
OUT=$S ACTING="--executor contact_standoff_m=0.023 --tip-shield" tools/screen_full.sh multi-push-random shield
# A cost of 0.05 per unfinished step (legmanip 0.1.30 --step-cost), each fine-tune from the bundled policy, trained
# as that policy was, plus the cost (run in parallel)
OMP_NUM_THREADS=1 $lm train --task multi-push-random --method ours --fidelity full --steps 4000 --buffer-size 4000 \
  --learning-starts 100 --n-envs 2 --seed 41 --out runs/mpr_cost --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt \
  --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 \
  --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5 --step-cost 0.05
OMP_NUM_THREADS=1 $lm train --task box-flip-push --method ours --fidelity full --steps 4000 --buffer-size 4000 \
  --learning-starts 100 --n-envs 2 --seed 42 --out runs/flip_cost --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/box-flip-push__ours.pt \
  --prior low-push --prior-fraction 0.25 --prior-bc-weight 1.0 --prior-margin-weight 1.0 --tip-shield \
  --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --step-cost 0.05
# Screens (full fidelity, MuJoCo, 40 episodes, acting as the task's bundled policy acts), e.g.
OUT=$S SEED=1 tools/screen_full.sh multi-push-fixed cost2000 runs/mpr_cost/policies/policy_0002000.pt
OUT=$S SEED=1 tools/screen_full.sh box-flip-push cost2000 runs/flip_cost/policies/policy_0002000.pt
# Summaries: .venv/bin/python tools/summarise_screens.py results/2026-12-22-s30/screens [--by-object | --pair A.json B.json]
# Refused actions stored as wasted steps (legmanip 0.1.30 --store-refusals, pcpolicy 0.1.11), each fine-tune from
# the bundled policy, trained as that policy was, plus the refusals (run in parallel)
OMP_NUM_THREADS=1 $lm train --task multi-push-random --method ours --fidelity full --steps 4000 --buffer-size 8000 \
  --learning-starts 100 --n-envs 2 --seed 43 --out runs/mpr_refuse --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt \
  --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 \
  --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5 --store-refusals
OMP_NUM_THREADS=1 $lm train --task box-flip-push --method ours --fidelity full --steps 4000 --buffer-size 8000 \
  --learning-starts 100 --n-envs 2 --seed 44 --out runs/flip_refuse --checkpoint-every 200 --eval-every 0 --no-progress \
  --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/box-flip-push__ours.pt \
  --prior low-push --prior-fraction 0.25 --prior-bc-weight 1.0 --prior-margin-weight 1.0 --tip-shield \
  --executor reach_crouch_m=0.05 --executor contact_standoff_m=0.023 --store-refusals
# The location mass on unreachable pairs, on the bundled policy's seed-1 multi-push-fixed observations
B=integration/src/legmanip/checkpoints
OMP_NUM_THREADS=1 .venv/bin/python results/2026-12-22-s30/probe/unreachable_mass.py 40 1 bundled=$B/multi-push-random__ours.pt \
  refuse2000=runs/mpr_refuse/policies/policy_0002000.pt cost2000=runs/mpr_cost/policies/policy_0002000.pt \
  her2000=runs/mpr_her/policies/policy_0002000.pt > results/2026-12-22-s30/probe/unreachable_mass_mpf_seed1.jsonl
