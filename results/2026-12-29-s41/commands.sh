#!/bin/bash
# Sessions 41-43 (2026-12-25): every command, in order, from the repo root with .venv built (2-core CPU dev machine,
# no device). Each run script is resumable: a cell whose JSON exists is skipped.
set -euo pipefail
r=results/2026-12-29-s41

# PyBullet cells of the walking comparison (ours on box-push-fixed and multi-push-fixed, the three baselines on the
# five tasks), walking closer with the push-reach test; walks keep the heading
bash $r/pybullet/run_pybullet.sh

# Diagnostics on the default acting path (legmanip 0.1.41): the left-leg-only falls, box-flip-push seed 11's steps
python $r/flip/flip_probe.py --task box-push-random --method ours-left-leg --lateral-offset -0.2 -0.1 --seed 0 \
  --episodes 6 --json --out $r/falls/probe_left_right_seed0.json 2> $r/falls/probe_left_right_seed0.log
python $r/flip/flip_probe.py --task box-flip-push --method ours --seed 11 --episodes 40 --json \
  --out $r/flip/probe_flip_seed11.json 2> $r/flip/probe_flip_seed11.log

# Screens: the pull guard, the ground clamp (its first cell only), wins by walks an episode
bash $r/pull/run_screen.sh
python $r/pull/pair.py > $r/pull/pairs.txt
bash $r/ground/run_screen.sh
python $r/ground/pair.py > $r/ground/pairs.txt
python $r/walk_counts.py > $r/walk_counts.txt

# The goal-facing walk: the screen's patch on box-flip-push 11-12 and multi-push-random 10; its last three cells ran
# with legmanip 0.1.42's eval (default42/run.sh's first lines), which ships it
bash $r/facing/run_screen.sh
bash $r/default42/run.sh
python $r/facing/pair.py > $r/facing/pairs.txt

# legmanip 0.1.42's default: the report's seed-0 rows, more seeds, PyBullet; paired with 0.1.41's files
bash $r/default42/run_seeds.sh
bash $r/default42/run_pybullet.sh
bash $r/default42/run_baselines.sh
bash $r/default42/run_pybullet_baselines.sh
python $r/default42/pair.py > $r/default42/pairs.txt
python $r/flip/flip_probe.py --task box-flip-push --method ours --seed 0 --episodes 40 --json \
  --out $r/flip42/probe_flip_seed0.json 2> $r/flip42/probe_flip_seed0.log
python $r/flip42/failures.py > $r/flip42/failures.txt

# The report
sh $r/report/command.sh
