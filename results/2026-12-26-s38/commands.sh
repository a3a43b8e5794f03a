#!/usr/bin/env bash
# Session 38 (2026-12-25): every command behind results/2026-12-26-s38/, in the order run (dev machine, 2 cores).
set -euo pipefail
source .venv/bin/activate
export OMP_NUM_THREADS=1
R=results/2026-12-26-s38
S36=results/2026-12-24-s36/flip/data
S37=results/2026-12-25-s37/flip/data
SHIPPED=integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt

# More robust labels (collect --jitter-runs 2, going on from the shipped flip ranker at caution 0), seeds 209-210 in
# parallel; stopped after 3 and 2 episodes (21 states) to free the cores once the offline probe below came out flat
for s in 209 210; do
  legmanip rerank collect --task box-flip-push --episodes 80 --seed $s --ranker $SHIPPED --caution 0 --jitter-runs 2 \
    --out $R/flip/robust/rj2_flip_seed$s.npz --progress > $R/flip/robust/rj2_flip_seed$s.json 2> $R/flip/robust/rj2_flip_seed$s.log
done

# Offline: robust against plain fits, each of session 37's robust files held out in turn (5 members each)
P="$S36/r0_flip_seed201.npz,$S36/r0_flip_seed202.npz,$S36/r1_flip_seed203.npz,$S36/r1_flip_seed204.npz,$S37/r2_flip_seed205.npz,$S37/r2_flip_seed206.npz"
RB="results/2026-12-25-s37/flip/robust/rj2_flip_seed207.npz,results/2026-12-25-s37/flip/robust/rj2_flip_seed208.npz"
python $R/flip/robust_probe.py 5 $P $RB > $R/flip/robust_probe.jsonl 2> $R/flip/robust_probe.log

# The shipped flip ranker acting over 9 pairs instead of 6 (legmanip 0.1.38's --rerank-pairs), seeds 0-6, two at a time
RERANK_FLAGS='--rerank-pairs 9' $R/flip/run_evals.sh p9 $SHIPPED 1 p9 $SHIPPED 2 p9 $SHIPPED 3 p9 $SHIPPED 4 \
  p9 $SHIPPED 5 p9 $SHIPPED 6 p9 $SHIPPED 0
python $R/flip/pair_arm.py p9 > $R/flip/p9_vs_shipped.txt

# The default acting path (legmanip 0.1.38: the bundled ranker acts by default on these tasks) against the opt-in
# files it should reproduce (results/2026-12-25-s37/flip/evals/r1c0_seed5.json, results/2026-12-24-s35/dagger/evals/
# ens5_multi-push-random_seed0.json): 40 of 40 episodes identical in each (checked inline)
legmanip eval --task box-flip-push --method ours --episodes 40 --seed 5 --json --out $R/default/box-flip-push_seed5.json
legmanip eval --task multi-push-random --method ours --episodes 40 --seed 0 --json --out $R/default/multi-push-random_seed0.json
# the default-path seed-0 flip run for the report (its episodes equal session 36's r1fp10c0_seed0.json)
legmanip eval --task box-flip-push --method ours --episodes 40 --seed 0 --json --out $R/default/box-flip-push_seed0.json

# A wider reach fallback: where none of the top 64 pairs is reachable, look for reachable pairs over the whole map
# (default acting path, seeds 0-6, two at a time); summary in widen/summary.txt (paired inline)
WIDEN=1 $R/flip/widen/run.sh w1 1 2 3 4 5 6 0

# The full table with the default path's rows (the reranked seed-0 runs)
$R/report/command.sh

# A 10-member flip ensemble: the shipped ranker's 5 members and round 2's 5 (results/2026-12-25-s37/flip/
# ranker_r2_fp10.pt), at caution 0; seeds 0-6, paired with the shipped ranker
python - <<'PY'
from legmanip import rerank
a = rerank.load_rankers("integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt")
b = rerank.load_rankers("results/2026-12-25-s37/flip/ranker_r2_fp10.pt")
rerank.save_rankers("results/2026-12-26-s38/flip/r1r2/ranker_r1r2.pt", a + b)
PY
E=$R/flip/r1r2/ranker_r1r2.pt
$R/flip/run_evals.sh r1r2 $E 1 r1r2 $E 2 r1r2 $E 3 r1r2 $E 4 r1r2 $E 5 r1r2 $E 6 r1r2 $E 0
python $R/flip/pair_arm.py r1r2 > $R/flip/r1r2_vs_shipped.txt
python $R/flip/pair_arm.py r1r2 --against bundled > $R/flip/r1r2_vs_bundled.txt

# One fit on every flip label file (rounds 0-2 and session 37's robust files as plain labels: 2236 states)
legmanip rerank fit --data $S36/r0_flip_seed201.npz $S36/r0_flip_seed202.npz $S36/r1_flip_seed203.npz \
  $S36/r1_flip_seed204.npz $S37/r2_flip_seed205.npz $S37/r2_flip_seed206.npz \
  results/2026-12-25-s37/flip/robust/rj2_flip_seed207.npz results/2026-12-25-s37/flip/robust/rj2_flip_seed208.npz \
  --members 5 --flip-penalty 0.10 --folds 0 --out $R/flip/all/ranker_all_fp10.pt > $R/flip/all/ranker_all_fp10.json
# Then its seeds 0-6, and the 10-member ensemble against the shipped ranker on fresh seeds 7-10 (both arms today)
$R/flip/queue.sh
python $R/flip/pair_arm.py all > $R/flip/all_vs_shipped.txt
python $R/flip/pair_arm.py r1r2 7 8 9 10 > $R/flip/r1r2_vs_shipped_fresh.txt
python $R/flip/pair_arm.py r1r2 0 1 2 3 4 5 6 7 8 9 10 > $R/flip/r1r2_vs_shipped_seeds0_10.txt
# PyBullet, seeds 0-3: the 10-member ensemble, paired with sessions 36-37's runs of the shipped ranker and of the
# policy alone (queued behind the MuJoCo runs)
$R/flip/pybullet/run.sh 0 1 2 3
python $R/flip/pybullet/pair.py 0 1 2 3 > $R/flip/pybullet/pair_seeds0123.txt
python $R/flip/ship_r1r2.py  # shipped: checkpoints/rankers/box-flip-push__ours.pt and its card
# The shipped 10-member ranker through the default path, seed 10: equal to flip/evals/r1r2_seed10.json (checked inline)
legmanip eval --task box-flip-push --method ours --episodes 40 --seed 10 --json --out $R/default/box-flip-push_seed10_shipped10.json
# ... and seed 0 in both simulators, for the report (equal to flip/evals/r1r2_seed0.json and flip/pybullet/r1r2_seed0.json)
legmanip eval --task box-flip-push --method ours --episodes 40 --seed 0 --json --out $R/default/box-flip-push_seed0_shipped10.json
legmanip eval --task box-flip-push --method ours --sim pybullet --episodes 40 --seed 0 --json \
  --out $R/default/box-flip-push_pybullet_seed0_shipped10.json
# The report again, with the shipped 10-member flip ranker's default-path seed-0 rows
$R/report/command.sh

# The same trick for the multi ranker: its five members and session 35's round-3 fit's five (results/2026-12-24-s35/
# dagger/ranker_r3_ens5.pt) in one file, caution 1, both multi tasks, seeds 0-4, paired with session 35's ens5 files
python - <<'PY'
from legmanip import rerank
a = rerank.load_rankers("integration/src/legmanip/checkpoints/rankers/multi-push-random__ours.pt")
b = rerank.load_rankers("results/2026-12-24-s35/dagger/ranker_r3_ens5.pt")
rerank.save_rankers("results/2026-12-26-s38/multi/r2r3/ranker_r2r3.pt", a + b)
PY
E=$R/multi/r2r3/ranker_r2r3.pt
$R/multi/run_evals.sh r2r3 $E multi-push-random 1 multi-push-random 2 multi-push-fixed 1 multi-push-fixed 2 \
  multi-push-random 0 multi-push-fixed 0 multi-push-random 3 multi-push-random 4 multi-push-fixed 3 multi-push-fixed 4
python $R/multi/pair.py r2r3 0 1 2 3 4 > $R/multi/r2r3_vs_shipped.txt

# A 15-member flip ensemble (the shipped 10 and flip/all's 5), seeds 0-12; the shipped ranker on fresh seeds 11-12
python - <<'PY'
from legmanip import rerank
a = rerank.load_rankers("integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt")
b = rerank.load_rankers("results/2026-12-26-s38/flip/all/ranker_all_fp10.pt")
rerank.save_rankers("results/2026-12-26-s38/flip/r1r2all/ranker_r1r2all.pt", a + b)
PY
E=$R/flip/r1r2all/ranker_r1r2all.pt
$R/flip/run_evals.sh r1r2all $E 11 shipped10 $SHIPPED 11 r1r2all $E 12 shipped10 $SHIPPED 12 r1r2all $E 0 \
  r1r2all $E 1 r1r2all $E 2 r1r2all $E 3 r1r2all $E 4 r1r2all $E 5 r1r2all $E 6 r1r2all $E 7 r1r2all $E 8 \
  r1r2all $E 9 r1r2all $E 10
# (stopped at 04:29 UTC after seeds 11, 12, 0 and 1, level with the shipped ranker, to close the session)
python $R/flip/pair_arm.py r1r2all --against shipped10 11 12 0 1 > $R/flip/r1r2all_vs_shipped10.txt
# (the shipped card then got measured.fresh_seeds_11_12 from shipped10_seed{11,12}.json, inline)

# DAgger round 3 for the flip, going on from the shipped 10-member ranker at caution 0, training seeds 211-212 in
# parallel, started near the session's end for the next one (collect saves after every episode; the .npz stay on the
# dev machine)
for s in 211 212; do
  legmanip rerank collect --task box-flip-push --episodes 80 --seed $s --ranker $SHIPPED --caution 0 \
    --out $R/flip/data/r3_flip_seed$s.npz --progress > $R/flip/data/r3_flip_seed$s.json 2> $R/flip/data/r3_flip_seed$s.log
done
# (both finished: 80 episodes each, 320 and 329 states; the chooser won 51 and 49 of them)

# Round 3's fit (rounds 0-3, 2465 states) and a 15-member ensemble (the shipped 10 and its 5), screened against the
# shipped ranker as time allowed (seeds 11, 12, 0, 1, 6, 4, 2, 3 in that order)
legmanip rerank fit --data $S36/r0_flip_seed201.npz $S36/r0_flip_seed202.npz $S36/r1_flip_seed203.npz \
  $S36/r1_flip_seed204.npz $S37/r2_flip_seed205.npz $S37/r2_flip_seed206.npz $R/flip/data/r3_flip_seed211.npz \
  $R/flip/data/r3_flip_seed212.npz --members 5 --flip-penalty 0.10 --folds 0 --out $R/flip/r3/ranker_r3_fp10.pt \
  > $R/flip/r3/ranker_r3_fp10.json
python - <<'PY'
from legmanip import rerank
a = rerank.load_rankers("integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt")
b = rerank.load_rankers("results/2026-12-26-s38/flip/r3/ranker_r3_fp10.pt")
rerank.save_rankers("results/2026-12-26-s38/flip/r3/ranker_r1r2r3.pt", a + b)
PY
E=$R/flip/r3/ranker_r1r2r3.pt
$R/flip/run_evals.sh r1r2r3 $E 11 r1r2r3 $E 12 r1r2r3 $E 0 r1r2r3 $E 1 r1r2r3 $E 6 r1r2r3 $E 4 r1r2r3 $E 2 r1r2r3 $E 3
python $R/flip/pair_arm.py r1r2r3 --against shipped10 11 12 0 1 6 4 2 3 > $R/flip/r1r2r3_vs_shipped10.txt
