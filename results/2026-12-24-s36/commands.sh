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
