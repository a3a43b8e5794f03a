#!/usr/bin/env bash
# Session 37 (2026-12-25): every command run, in order, from the repository root with .venv active and
# OMP_NUM_THREADS=1 (2-core CPU dev machine, no device).
set -euo pipefail
R=results/2026-12-25-s37
S36=results/2026-12-24-s36/flip/data
SHIPPED=integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt

# box-flip-push, DAgger round 2: labels going on from the shipped (round-1) flip ranker's choice at its card's caution 0
# (training seeds 205 and 206, in parallel)
for s in 205 206; do
  legmanip rerank collect --task box-flip-push --episodes 80 --seed $s --ranker $SHIPPED --caution 0 \
    --out $R/flip/data/r2_flip_seed$s.npz --progress > $R/flip/data/r2_flip_seed$s.json 2> $R/flip/data/r2_flip_seed$s.log
done

# Offline, beside the collection: goal-tilt features (a 3-D rigid fit of the goal flow) in the held-out-box folds
(cd $R/flip && python tilt_features.py ../../../$S36/r0_flip_seed20{1,2}.npz ../../../$S36/r1_flip_seed20{3,4}.npz \
  > tilt_features.jsonl)

# The round-2 ensemble (rounds 0, 1 and 2), as the shipped one was fitted
legmanip rerank fit --data $S36/r0_flip_seed20{1,2}.npz $S36/r1_flip_seed20{3,4}.npz $R/flip/data/r2_flip_seed20{5,6}.npz \
  --members 5 --flip-penalty 0.10 --caution 0 --out $R/flip/ranker_r2_fp10.pt > $R/flip/ranker_r2_fp10.json \
  2> $R/flip/ranker_r2_fp10.folds.log

# Screens, 40 episodes a seed, two at a time (run_evals.sh NAME RANKER|none SEED): the bundled flip policy on the
# fresh seeds 5 and 6; the shipped ranker (r1c0) on 5 and 6; the round-2 ensemble (r2c0) on 0-6; all at caution 0
$R/flip/run_evals.sh bundled none 5
for s in 0 1 2 3 4 5; do $R/flip/run_evals.sh r2c0 $R/flip/ranker_r2_fp10.pt $s; done  # beside the next line
$R/flip/run_evals.sh bundled none 6; $R/flip/run_evals.sh r1c0 $SHIPPED 5; $R/flip/run_evals.sh r1c0 $SHIPPED 6
$R/flip/run_evals.sh r2c0 $R/flip/ranker_r2_fp10.pt 6

# Offline: a multi-push-fixed-only fit against the shipped recipe (all multi files), scored on the held-out objects'
# multi-push-fixed states (session 35's label files)
P=../../../results/2026-12-24-s35/dagger/data/pkg
(cd $R/mpf && python task_folds.py 4 $P/v2_mpf_train_seed105.npz,$P/v3_mpf_train_seed106.npz,$P/r3_mpf_train_seed108.npz \
  $P/train_mpr_seed101.npz,$P/train_mpr_seed102.npz,$P/own_mpr_seed103.npz,$P/v2_mpr_train_seed104.npz,$P/v3_mpr_train_seed107.npz,$P/r4_mpr_train_seed109.npz \
  > task_folds.jsonl)

# Offline: fit settings in the held-out-box folds (rounds 0-2; width, epochs, win bonus)
L="../../../$S36/r0_flip_seed201.npz ../../../$S36/r0_flip_seed202.npz ../../../$S36/r1_flip_seed203.npz ../../../$S36/r1_flip_seed204.npz data/r2_flip_seed205.npz data/r2_flip_seed206.npz"
(cd $R/flip && python capacity_folds.py 128 60 0.10 $L > cap_w128.jsonl; python capacity_folds.py 64 60 0.20 $L > cap_wb20.jsonl)
(cd $R/flip && python capacity_folds.py 64 120 0.10 $L > cap_e120.jsonl; python capacity_folds.py 256 120 0.10 $L > cap_w256e120.jsonl)
results/2026-12-25-s37/mpf/run_evals.sh 0 0 1 2 3 4  # the multi ranker at caution 0, both multi tasks, seeds 0-4

# Offline: a ranker that sees the cloud around each contact (rounds 0-1 -> round 2; 3 members at OMP 2, then 5 at
# 64 and 128 points)
S37=results/2026-12-25-s37/flip/data
A="$S36/r0_flip_seed201.npz,$S36/r0_flip_seed202.npz,$S36/r1_flip_seed203.npz,$S36/r1_flip_seed204.npz $S37/r2_flip_seed205.npz,$S37/r2_flip_seed206.npz"
OMP_NUM_THREADS=2 python $R/flip/cloud_ranker.py 3 $A > $R/flip/cloud_ranker.jsonl
python $R/flip/cloud_ranker.py 5 $A > $R/flip/cloud_ranker_p64_m5.jsonl
N_POINTS=128 python $R/flip/cloud_ranker.py 5 $A > $R/flip/cloud_ranker_p128_m5.jsonl

# Offline, the other probes on the same labels
python $R/flip/r1_regret.py $SHIPPED $S37/r2_flip_seed205.npz $S37/r2_flip_seed206.npz > $R/flip/r1_regret.jsonl
python $R/flip/flip_predictable.py ${A% *} ${A#* } $SHIPPED > $R/flip/flip_predictable.jsonl
python $R/flip/phase_rankers.py ${A% *} ${A#* } > $R/flip/phase_rankers.jsonl

# How repeatable a flip push is: seed 1's first states, each candidate as proposed and 3 jittered runs (two in parallel)
(cd $R/flip && python jitter_outcomes.py 1 0 5 3 > jitter_seed1_a.jsonl; python jitter_outcomes.py 1 6 11 3 > jitter_seed1_b.jsonl)
(cd $R/flip && python jitter_summary.py jitter_seed1_*.jsonl > jitter_summary.json)

# PyBullet, seeds 2 and 3: the bundled flip policy and the same with the shipped flip ranker (both arms today)
results/2026-12-25-s37/flip/pybullet/run.sh 2 3
# (paired inline with tools/summarise_screens.py paired / mcnemar_p -> flip/pybullet/pair_seeds23.txt)

# Robust labels (legmanip 0.1.37's collect --jitter-runs): each candidate also run twice with its push jittered, going
# on from the shipped flip ranker at caution 0, training seeds 207 and 208 (in parallel); started near the session's
# end for the next one (collect saves after every episode; the .npz stay on the dev machine)
for s in 207 208; do
  legmanip rerank collect --task box-flip-push --episodes 80 --seed $s --ranker $SHIPPED --caution 0 --jitter-runs 2 \
    --out $R/flip/robust/rj2_flip_seed$s.npz --progress > $R/flip/robust/rj2_flip_seed$s.json 2> $R/flip/robust/rj2_flip_seed$s.log
done
# (stopped at 02:41 UTC after 54 and 52 episodes, 212 and 208 states, to close the session; the .npz hold them)
