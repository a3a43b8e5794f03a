#!/bin/bash
# Session 40 (2026-12-25): every command, in order, from the repo root with .venv built (2-core CPU dev machine).
set -euo pipefail
a=results/2026-12-28-s40/approach

# The approach probe on the default acting path (legmanip 0.1.39's code), seed 0, four tasks; then the same with
# the push-reach test (legmanip 0.1.40, --executor push_reach_m=0.01) and no walking
bash $a/run_probe.sh
bash $a/run_reach.sh
python3 $a/summarise.py "$a/probe_*.log"
python3 $a/summarise.py "$a/reach10_*.log"
python3 $a/pair.py $a/probe_multi-push-random_seed0.json $a/reach10_multi-push-random_seed0.json \
  $a/probe_box-flip-push_seed0.json $a/reach10_box-flip-push_seed0.json \
  $a/probe_multi-push-fixed_seed0.json $a/reach10_multi-push-fixed_seed0.json \
  $a/probe_box-push-random_seed0.json $a/reach10_box-push-random_seed0.json > $a/pairs_reach10.txt

# Walking closer with the push-reach test (--walk-closer --executor push_reach_m=0.01): MuJoCo queues, PyBullet,
# the other seed-0 rows, then the depth screen (push_reach_m=0.02)
bash $a/run_walk_reach.sh $a/queue1.txt
bash $a/run_walk_reach.sh $a/queue2.txt
bash $a/run_walk_reach_sim.sh $a/queue3.txt
bash $a/run_items.sh
bash $a/run_depth.sh
bash $a/run_fresh.sh
bash $a/run_depth30.sh
bash $a/run_fresh_walk.sh
bash $a/run_baselines.sh
for t in box-flip-push multi-push-random multi-push-fixed; do
  python3 $a/pair_walk.py $t ours 0 1 2 3 4 5 6 7 8 9 10
done > $a/pairs_walk.txt
python3 $a/pair_walk.py box-push-random ours 0 >> $a/pairs_walk.txt
python3 $a/pair_walk.py box-push-random planning 0 >> $a/pairs_walk.txt
python3 $a/pair_items.py > $a/pairs_items.txt
python3 $a/pair_depth.py > $a/pairs_depth.txt
python3 $a/pair_fresh.py > $a/pairs_fresh.txt

# The report, both comparisons
sh results/2026-12-28-s40/report/command.sh

# Benchmarks, alternating with session 39's code (git worktree add /tmp/wt40 6cfbf3f)
export OMP_NUM_THREADS=1
for i in 1 2 3 4; do
  .venv/bin/legmanip bench --json --steps 4 --updates 10 > results/2026-12-28-s40/bench/new_$i.json
  PYTHONPATH=/tmp/wt40/integration/src:/tmp/wt40/packages/legctl/src .venv/bin/legmanip bench --json --steps 4 \
    --updates 10 > results/2026-12-28-s40/bench/old_$i.json
done
.venv/bin/python -m legctl bench --json > results/2026-12-28-s40/bench/legctl_new.json
PYTHONPATH=/tmp/wt40/packages/legctl/src .venv/bin/python -m legctl bench --json > results/2026-12-28-s40/bench/legctl_old.json
for i in 2 3; do
  PYTHONPATH=/tmp/wt40/packages/legctl/src .venv/bin/python -m legctl bench --json > results/2026-12-28-s40/bench/legctl_old_$i.json
  .venv/bin/python -m legctl bench --json > results/2026-12-28-s40/bench/legctl_new_$i.json
done
