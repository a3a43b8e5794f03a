#!/usr/bin/env bash
# Session 32's commands, in the order they ran (2-core CPU dev machine, no device). From the repository root.
set -euo pipefail
S=results/2026-12-24-s32

# One level push high on a box's back face, commanded 1-8 cm, at full fidelity, per foot stiffness
# (first/: friction 1.0 and 0.5 at 450 and 1350 N/m, before the tilt column was added)
for kp in 450 1350; do OMP_NUM_THREADS=1 FIDELITY=full KP=$kp FRICTIONS=1.0,0.5 python $S/push-gain/push_gain.py > $S/push-gain/first/kp$kp.jsonl; done
for kp in 450 900; do OMP_NUM_THREADS=1 FIDELITY=full KP=$kp FRICTIONS=1.0 python $S/push-gain/push_gain.py > $S/push-gain/full_kp${kp}_f1.jsonl; done

# The bundled policies acting with a stiffer foot (seed 1, 40 episodes, full fidelity)
FL="--executor contact_standoff_m=0.023 --executor reach_crouch_m=0.05 --tip-shield"
for kp in 450 900 1350; do
  OUT=$S/kp ACTING="$FL --executor manipulation_kp_n_per_m=$kp" tools/screen_full.sh box-flip-push kp$kp
done
OUT=$S/kp ACTING="--executor contact_standoff_m=0.023 --executor manipulation_kp_n_per_m=900" \
  tools/screen_full.sh multi-push-fixed kp900

# The bundled flip policy fine-tuned with a stiffer foot (its own recipe, plus the stiffness; both in parallel)
for kp in 900 1350; do
  OMP_NUM_THREADS=1 legmanip train --task box-flip-push --method ours --fidelity full --steps 2400 --learning-starts 100 \
    --n-envs 2 --seed 21 --out runs/flip_kp$kp --checkpoint-every 200 --eval-every 0 --no-progress --reach-filter \
    --learner-threads 1 --init-from integration/src/legmanip/checkpoints/box-flip-push__ours.pt --prior low-push \
    --prior-fraction 0.25 --prior-bc-weight 1.0 --prior-margin-weight 1.0 --tip-shield --executor reach_crouch_m=0.05 \
    --executor contact_standoff_m=0.023 --executor manipulation_kp_n_per_m=$kp &
done
wait

# Screens of the fine-tunes, acting at the stiffness they were trained with (the policy copied out of runs/ first)
for kp in 900 1350; do for step in 1200 2000; do
  cp runs/flip_kp$kp/policies/policy_000$step.pt /tmp/flip_kp${kp}_$step.pt
  OUT=$S/kp ACTING="$FL --executor manipulation_kp_n_per_m=$kp" tools/screen_full.sh box-flip-push ft${kp}_$step /tmp/flip_kp${kp}_$step.pt
done; done
cp runs/flip_kp900/policies/policy_0002400.pt /tmp/flip_kp900_2400.pt
for seed in 1 0 2; do
  SEED=$seed OUT=$S/kp ACTING="$FL --executor manipulation_kp_n_per_m=900" tools/screen_full.sh box-flip-push ft900_2400 /tmp/flip_kp900_2400.pt
done

# The multi policy's pushes as rigid motions, without and with the push line
OMP_NUM_THREADS=1 python $S/trace/step_trace_pose.py multi-push-random 40 1 > $S/trace/mpr_bundled_seed1_pose.jsonl
OMP_NUM_THREADS=1 MAX_OFFSET_M=0.015 python $S/trace/trace_with_probe.py $S/push-line/push_line.py multi-push-random 40 1 \
  > $S/trace/mpr_line15_seed1_pose.jsonl
python $S/trace/summarise_pose.py $S/trace/mpr_bundled_seed1_pose.jsonl

# The push line on the multi tasks (seeds 1 and 2 at 1.5 cm, seed 1 at 1.0 cm, seed 0 after the choice), then seeds 3, 4
for t in multi-push-fixed multi-push-random; do
  for seed in 1 2 0; do
    SEED=$seed OUT=$S/push-line PROBE=$S/push-line/push_line.py MAX_OFFSET_M=0.015 ACTING="--executor contact_standoff_m=0.023" \
      tools/screen_full.sh $t line15
  done
  OUT=$S/push-line PROBE=$S/push-line/push_line.py MAX_OFFSET_M=0.01 ACTING="--executor contact_standoff_m=0.023" \
    tools/screen_full.sh $t line10
done
$S/push-line/more_seeds.sh
python $S/push-line/pooled.py

# The push line after the flip, inside the tip shield
for seed in 1 2; do
  SEED=$seed OUT=$S/push-line PROBE=$S/push-line/push_line_flip.py MAX_OFFSET_M=0.015 ACTING="$FL" tools/screen_full.sh box-flip-push line15
done

# The bundled flip policy on seeds 3 and 4, and its pose trace on seed 1
for seed in 3 4; do SEED=$seed OUT=$S/kp ACTING="$FL" tools/screen_full.sh box-flip-push bundled; done
OMP_NUM_THREADS=1 python $S/trace/step_trace_pose.py box-flip-push 40 1 > $S/trace/flip_bundled_seed1_pose.jsonl

# A cap on push length near the goal (seed 1)
for t in multi-push-fixed multi-push-random; do
  OUT=$S/push-cap PROBE=$S/push-cap/push_cap.py CAP_RATIO=1.5 ACTING="--executor contact_standoff_m=0.023" tools/screen_full.sh $t cap15
done

# The box policy as the push stage after the flip policy's flip (seed 1 both rows; the 900 N/m row rerun after
# legctl 0.1.9, the first run kept in flip-stage/before-fix/), then seeds 2 and 3 at 450 N/m
$S/flip-stage/box_push_stage.sh
for seed in 2 3; do SEED=$seed BOX_ONLY=1 $S/flip-stage/box_push_stage.sh; done

# Benchmarks against the session's base (a worktree of e3653ef at /tmp/wt32)
$S/bench_pair.sh > $S/bench_pair.log
$S/legctl_pair.sh > $S/legctl_pair.log
$S/legctl_pair.sh > $S/legctl_pair_after_mend.log  # after the review mend
