#!/usr/bin/env bash
# Session 36 (2026-12-24): every command run, in order, from the repository root with .venv active and
# OMP_NUM_THREADS=1 (2-core CPU dev machine, no device).
set -euo pipefail
R=results/2026-12-24-s36

# blob067: is there a push that slides it without tipping it? (multi-push-fixed, held-out, seed 0 / 80 episodes)
(cd $R/blob067 && python steep_push.py 0.02,0.03 0,0.3,0.6,1.0 40 > grid_a.jsonl)
(cd $R/blob067 && python steep_push.py 0.045,0.06 0,0.3,0.6,1.0 40 > grid_b.jsonl)
(cd $R/blob067 && python steep_push.py 0.01,0.015 0.15,0.3,0.45,0.6,0.75 80 > grid_c.jsonl)
(cd $R/blob067 && python steep_push.py 0.02,0.025 0.15,0.3,0.45,0.6,0.75 80 > grid_d.jsonl)

# box-flip-push: the privileged lookahead that counts a flip first (seeds 1 and 2, in parallel)
for s in 1 2; do (cd $R/flip && SEED=$s PENALTY_M=0.10 python flip_first.py 40 ff10_seed$s.json); done

# box-flip-push: lookahead labels for a ranker, advancing by the bundled flip policy's pick (round 0)
for s in 201 202; do
  legmanip rerank collect --task box-flip-push --episodes 80 --seed $s --out $R/flip/data/r0_flip_seed$s.npz --progress \
    > $R/flip/data/r0_flip_seed$s.json
done

# The round-0 flip ranker: five members, flip penalty 10 cm; screened on seeds 1 and 2
legmanip rerank fit --data $R/flip/data/r0_flip_seed201.npz $R/flip/data/r0_flip_seed202.npz --members 5 --flip-penalty 0.10 \
  --out $R/flip/ranker_r0_fp10.pt > $R/flip/ranker_r0_fp10.json 2> $R/flip/ranker_r0_fp10.folds.log
for s in 1 2; do
  legmanip eval --task box-flip-push --method ours --episodes 40 --seed $s --rerank $R/flip/ranker_r0_fp10.pt --json \
    --out $R/flip/evals/r0fp10_seed$s.json
done

# DAgger round 1: labels going on from the round-0 ranker's choice
for s in 203 204; do
  legmanip rerank collect --task box-flip-push --episodes 80 --seed $s --ranker $R/flip/ranker_r0_fp10.pt \
    --out $R/flip/data/r1_flip_seed$s.npz --progress > $R/flip/data/r1_flip_seed$s.json
done
# (stopped at 61 and 59 episodes to leave time for the screens; collect saves after every episode)

# Offline: the round-0 ensemble's held-out-box folds at cautions 0 / 0.5 / 1, with and without the flip penalty
(cd $R/flip && python caution_folds.py data/r0_flip_seed201.npz data/r0_flip_seed202.npz > caution_folds.jsonl)

# The round-1 ensemble (round 0 + 1 labels), screened on seeds 1 and 2 at cautions 0 and 1
legmanip rerank fit --data $R/flip/data/r0_flip_seed20{1,2}.npz $R/flip/data/r1_flip_seed20{3,4}.npz --members 5 \
  --flip-penalty 0.10 --caution 0 --out $R/flip/ranker_r1_fp10.pt > $R/flip/ranker_r1_fp10.json 2> $R/flip/ranker_r1_fp10.folds.log
for s in 1 2; do for c in 0 1; do
  legmanip eval --task box-flip-push --method ours --episodes 40 --seed $s --rerank $R/flip/ranker_r1_fp10.pt \
    --rerank-caution $c --json --out $R/flip/evals/r1fp10c${c}_seed$s.json
done; done
# ... and at caution 0 on the untouched seeds 0, 3 and 4
for s in 0 3 4; do
  legmanip eval --task box-flip-push --method ours --episodes 40 --seed $s --rerank $R/flip/ranker_r1_fp10.pt \
    --rerank-caution 0 --json --out $R/flip/evals/r1fp10c0_seed$s.json
done

# Five-seed pairing with the bundled policy's runs of the same episodes (the script inline in the session: paired,
# mcnemar_p from tools/summarise_screens.py) -> flip/r1fp10c0_vs_bundled.txt
# Shipped as checkpoints/rankers/box-flip-push__ours.pt (a copy of flip/ranker_r1_fp10.pt); through eval:
legmanip eval --task box-flip-push --method ours --episodes 40 --seed 4 --rerank bundled --json \
  --out $R/flip/evals/bundled_rerank_seed4.json

# PyBullet, seeds 0 and 1: the bundled flip policy, and the same with the shipped flip ranker (both arms run today)
for s in 0 1; do
  legmanip eval --task box-flip-push --method ours --sim pybullet --episodes 40 --seed $s --json --out $R/flip/pybullet/bundled_seed$s.json
  legmanip eval --task box-flip-push --method ours --sim pybullet --episodes 40 --seed $s --rerank bundled --json \
    --out $R/flip/pybullet/rerank_seed$s.json
done

# The package's rule against the probe's: legmanip lookahead --flip-penalty on seed 1's first 6 episodes
legmanip lookahead --task box-flip-push --flip-penalty 0.10 --episodes 6 --seed 1 --json \
  --out $R/flip/lookahead_fp10_seed1_6eps.json
