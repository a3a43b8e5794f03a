#!/bin/sh
# Session 39's commands, from the repo root with .venv built (make demo or make test builds it).
set -e
R=results/2026-12-27-s39
export OMP_NUM_THREADS=1
# The first probe (before --walk-closer existed; it now calls legmanip.executor.walk_to)
(cd $R/walk && MODE=before ../../../.venv/bin/python probe.py --task box-flip-push --method ours --seed 0 --json --out before_seed0.json > before_seed0.log 2>&1)
(cd $R/walk && MODE=after ../../../.venv/bin/python probe.py --task box-flip-push --method ours --seed 0 --json --out after_seed0.json > after_seed0.log 2>&1)
(cd $R/walk && MODE=before ../../../.venv/bin/python probe.py --task multi-push-random --method ours --seed 0 --json --out before_mpr_seed0.json > before_mpr_seed0.log 2>&1)
(cd $R/walk && MODE=before ../../../.venv/bin/python probe.py --task multi-push-fixed --method ours --seed 0 --json --out before_mpf_seed0.json > before_mpf_seed0.log 2>&1)
# legmanip eval --walk-closer
(cd $R/walk && ../../../.venv/bin/legmanip eval --task box-flip-push --method ours --seed 0 --walk-closer --json --out wc_flip_seed0.json > wc_flip_seed0.log 2>&1)
bash $R/walk/run_evals.sh box-flip-push 1 2 3 4 5 6
bash $R/walk/run_evals.sh multi-push-random 1 2 3 4
bash $R/walk/run_evals.sh multi-push-fixed 1 2 3 4
bash $R/walk/run_evals.sh box-flip-push 7 8 9 10
bash $R/walk/run_more.sh
bash $R/walk/run_items.sh
for t in "box-flip-push 0 1 2 3 4 5 6 7 8 9 10" "multi-push-random 0 1 2 3 4" "multi-push-fixed 0 1 2 3 4"; do
  .venv/bin/python $R/walk/pair.py $t; done > $R/walk/pairs.txt
.venv/bin/python $R/walk/pair_items.py > $R/walk/pairs_items.txt
.venv/bin/python $R/walk/fall_trace.py --task box-push-random --method ours-left-leg --lateral-offset -0.2 -0.1 \
  --walk-closer --episodes 2 --progress --json --out /tmp/ft.json 2> $R/walk/fall_trace_left_leg_eps0-1.log > /dev/null
# The widened privileged ceiling, and the plain one on the same episodes
(cd $R/variants && ../../../.venv/bin/python ceiling.py --task box-flip-push --flip-penalty 0.10 --seed 2 --json --progress --out wide_seed2.json > wide_seed2.log 2>&1)
(cd $R/variants && VARIANTS=0 ../../../.venv/bin/python ceiling.py --task box-flip-push --flip-penalty 0.10 --seed 2 --json --progress --out plain_seed2.json > plain_seed2.log 2>&1)
.venv/bin/python $R/walk/fall_trace.py --task box-push-random --method ours-left-leg --lateral-offset -0.2 -0.1 \
  --walk-closer --episodes 6 --progress --json --out /tmp/ft.json 2> $R/walk/fall_trace_left_leg_eps0-5.log > /dev/null
bash $R/walk/run_pybullet.sh
.venv/bin/python $R/walk/push_trace.py --task box-push-random --method planning --walk-closer --episodes 1 --json \
  --out /tmp/pt.json 2>&1 > /dev/null | grep "WALK\|STEP" > $R/walk/push_trace_planning_ep0.log
sh $R/report/command.sh
