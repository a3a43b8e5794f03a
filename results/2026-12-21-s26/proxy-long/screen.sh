#!/bin/sh
# Screens runs/mpr_proxy_long's policies on seed 1 as training saves them (run from the repository root).
ACTING="--executor contact_standoff_m=0.023" OUT=results/2026-12-21-s26/proxy-long \
  tools/screen_as_saved.sh multi-push-fixed,multi-push-random mpr_proxy_long runs/mpr_proxy_long "$@"
# runs/mpr_pl_full (the 6000-step proxy policy fine-tuned at full fidelity), screened the same way:
#   ACTING="--executor contact_standoff_m=0.023" OUT=results/2026-12-21-s26/proxy-long \
#     tools/screen_as_saved.sh multi-push-fixed,multi-push-random mpr_pl_full runs/mpr_pl_full 800 1200 1600
# The proxy rows (*_proxy40.json): legmanip eval --task T --method ours --sim mujoco --fidelity proxy --episodes 40
#   --seed 1 --json [--executor contact_standoff_m=0.023 --checkpoint runs/mpr_proxy_long/policies/policy_0006000.pt]
# ... resumed to 2400 steps (the same command with --steps 2400 --resume) and screened at 2000 2400; its 2400-step policy
# on seeds 2 and 3: SEED=2|3 ACTING="--executor contact_standoff_m=0.023" OUT=results/2026-12-21-s26/proxy-long \
#   tools/screen_full.sh TASK mpr_pl_full_2400 runs/mpr_pl_full/policies/policy_0002400.pt
