# Session 33 commands (2-core CPU dev machine, no device)
# Multi fine-tune at a stiffer pushing foot (900 N/m), the bundled multi recipe from the bundled policy
OMP_NUM_THREADS=1 .venv/bin/legmanip train --task multi-push-random --method ours --fidelity full --steps 2400 --learning-starts 100 --n-envs 2 --seed 12 --out runs/mpr_kp900 --checkpoint-every 200 --eval-every 0 --no-progress --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt --executor contact_standoff_m=0.023 --executor manipulation_kp_n_per_m=900 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5
# Multi fine-tune under the push line (legmanip 0.1.33's --map-constraint), the same recipe
OMP_NUM_THREADS=1 .venv/bin/legmanip train --task multi-push-random --method ours --fidelity full --steps 2400 --learning-starts 100 --n-envs 2 --seed 13 --out runs/mpr_line15 --checkpoint-every 200 --eval-every 0 --no-progress --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5 --map-constraint legmanip.push_line:PushLineConstraint --map-constraint-set max_offset_m=0.015
# Screens (seed 1, 40 episodes, full fidelity) of the 900 N/m fine-tune, acting at 900 N/m
OUT=results/2026-12-24-s33/kp900 ACTING="--executor contact_standoff_m=0.023 --executor manipulation_kp_n_per_m=900" tools/screen_full.sh multi-push-fixed kp900_2400 runs/mpr_kp900/policies/policy_0002400.pt
OUT=results/2026-12-24-s33/kp900 ACTING="--executor contact_standoff_m=0.023 --executor manipulation_kp_n_per_m=900" tools/screen_full.sh multi-push-random kp900_2400 runs/mpr_kp900/policies/policy_0002400.pt
# Screens (seed 1) of the push-line fine-tune, acting under the push line
LA="--executor contact_standoff_m=0.023 --map-constraint legmanip.push_line:PushLineConstraint --map-constraint-set max_offset_m=0.015"
OUT=results/2026-12-24-s33/line15 ACTING="$LA" tools/screen_full.sh multi-push-fixed line15_2400 runs/mpr_line15/policies/policy_0002400.pt
OUT=results/2026-12-24-s33/line15 ACTING="$LA" tools/screen_full.sh multi-push-random line15_2400 runs/mpr_line15/policies/policy_0002400.pt
OUT=results/2026-12-24-s33/line15 ACTING="$LA" tools/screen_full.sh multi-push-fixed line15_1200 runs/mpr_line15/policies/policy_0001200.pt
# Flip: 450 N/m for the flip, 900 N/m once the goal face is up (probe), the bundled policy's acting flags
for s in 1 2; do SEED=$s OUT=results/2026-12-24-s33/phase-kp PROBE=results/2026-12-24-s33/phase-kp/phase_kp.py tools/screen_full.sh box-flip-push phase900; done
# Flip: the tip shield's contact height, through the plug-in point (the bundled flip policy's other acting flags), seed 1
# (no PT: the bundled record's acts_with adds the 3.5 cm shield too, so the plug-in can only narrow it: 3.5 and 2.5 cm)
for h in 0.035 0.025; do OUT=results/2026-12-24-s33/shield-height ACTING="--executor contact_standoff_m=0.023 --executor reach_crouch_m=0.05 --map-constraint legmanip.tip_shield:TipShieldConstraint --map-constraint-set max_contact_height_m=$h" tools/screen_full.sh box-flip-push plug_h$h; done
# the bundled file named as a checkpoint, so its acts_with shield is off and the plug-in is the only shield
PT=integration/src/legmanip/checkpoints/box-flip-push__ours.pt
for h in 0.035 0.045; do OUT=results/2026-12-24-s33/shield-height ACTING="--executor contact_standoff_m=0.023 --executor reach_crouch_m=0.05 --map-constraint legmanip.tip_shield:TipShieldConstraint --map-constraint-set max_contact_height_m=$h" tools/screen_full.sh box-flip-push alone_h$h $PT; done
# Control: the same recipe from the bundled multi policy with nothing changed (another seed), to tell a lever from the fine-tune itself
OMP_NUM_THREADS=1 .venv/bin/legmanip train --task multi-push-random --method ours --fidelity full --steps 2400 --learning-starts 100 --n-envs 2 --seed 14 --out runs/mpr_control --checkpoint-every 200 --eval-every 0 --no-progress --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5
SEED=2 OUT=results/2026-12-24-s33/line15 ACTING="$LA" tools/screen_full.sh multi-push-random line15_2400 runs/mpr_line15/policies/policy_0002400.pt
# A second control seed
OMP_NUM_THREADS=1 .venv/bin/legmanip train --task multi-push-random --method ours --fidelity full --steps 2400 --learning-starts 100 --n-envs 2 --seed 15 --out runs/mpr_control2 --checkpoint-every 200 --eval-every 0 --no-progress --reach-filter --learner-threads 1 --init-from integration/src/legmanip/checkpoints/multi-push-random__ours.pt --executor contact_standoff_m=0.023 --prior planning --prior-fraction 0.25 --prior-bc-weight 0.5 --prior-margin-weight 0.5 --task-set mesh_height_scale=0.4,1.0 --learning-rate 3e-5
SEED=0 OUT=results/2026-12-24-s33/line15 ACTING="$LA" tools/screen_full.sh multi-push-random line15_2400 runs/mpr_line15/policies/policy_0002400.pt
# Screens (seed 1) of the two controls, acting as the bundled multi policy does
for run in control control2; do for t in multi-push-fixed multi-push-random; do OUT=results/2026-12-24-s33/control ACTING="--executor contact_standoff_m=0.023" tools/screen_full.sh $t ${run}_2400 runs/mpr_$run/policies/policy_0002400.pt; done; done
# The controls on multi-push-random seeds 0 and 2, beside the push-line fine-tune's
for run in control control2; do for s in 0 2; do SEED=$s OUT=results/2026-12-24-s33/control ACTING="--executor contact_standoff_m=0.023" tools/screen_full.sh multi-push-random ${run}_2400 runs/mpr_$run/policies/policy_0002400.pt; done; done
