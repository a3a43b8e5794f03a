#!/bin/bash
# Session 44 (2026-12-25), every command, in the order run, from the repository root (2-core CPU dev machine).
# Each script is resumable: a cell whose JSON exists is skipped.

# The re-centring screen: --recentre-m 0.06 and 0.10 on box-flip-push seeds 14-15 (and 0.06 on multi-push-random
# seed 13), against the default acting path (0.1.42) on the same episodes
bash results/2026-12-30-s44/recentre/run_screen.sh
# The confirmation at 0.10 on the seeds 0.1.42's default was measured on (stopped after box-push-fixed lost;
# the multi cells of seeds 2-4 never finished), then the rest of its flip seeds
bash results/2026-12-30-s44/recentre/run_confirm.sh
bash results/2026-12-30-s44/recentre/run_confirm_flip.sh
# legmanip 0.1.43's default (the flip policy's record re-centres): PyBullet flip seeds 0-2, box-push-random
# (unchanged path) and the MuJoCo flip row at seed 0
bash results/2026-12-30-s44/default43/run.sh
# Two more distances on the screen's seeds
bash results/2026-12-30-s44/recentre/run_thresholds.sh
bash results/2026-12-30-s44/default43/run_flip_mujoco.sh
# The flip ranker under re-centring (--rerank none on the screen's seeds); run after the multi and flip probes below
bash results/2026-12-30-s44/recentre/run_norank.sh
# Pairs (McNemar's exact test)
.venv/bin/python results/2026-12-30-s44/recentre/pair.py > results/2026-12-30-s44/recentre/pairs.txt
.venv/bin/python results/2026-12-30-s44/default43/pair.py > results/2026-12-30-s44/default43/pairs.txt
# The multi policy's losses, step by step (session 43's flip probe on multi-push-random seed 0, 0.1.43)
OMP_NUM_THREADS=1 .venv/bin/python results/2026-12-29-s41/flip/flip_probe.py --task multi-push-random --method ours \
  --seed 0 --episodes 40 --json --out results/2026-12-30-s44/multi/probe_mpr_seed0.json \
  2> results/2026-12-30-s44/multi/probe_mpr_seed0.log
.venv/bin/python tools/probe_failures.py results/2026-12-30-s44/multi/probe_mpr_seed0.log \
  results/2026-12-30-s44/multi/probe_mpr_seed0.json > results/2026-12-30-s44/multi/failures.txt
# A shorter push for the multi policy
bash results/2026-12-30-s44/multi/run_motion.sh
.venv/bin/python results/2026-12-30-s44/multi/pair.py > results/2026-12-30-s44/multi/pairs.txt
# The flip's losses under 0.1.43, step by step
OMP_NUM_THREADS=1 .venv/bin/python results/2026-12-29-s41/flip/flip_probe.py --task box-flip-push --method ours \
  --seed 0 --episodes 40 --json --out results/2026-12-30-s44/flip43/probe_flip_seed0.json \
  2> results/2026-12-30-s44/flip43/probe_flip_seed0.log
.venv/bin/python tools/probe_failures.py results/2026-12-30-s44/flip43/probe_flip_seed0.log \
  results/2026-12-30-s44/flip43/probe_flip_seed0.json > results/2026-12-30-s44/flip43/failures.txt
# Contacts in the lower part of the object only, for the multi policy
bash results/2026-12-30-s44/low/run_screen.sh
.venv/bin/python results/2026-12-30-s44/low/pair.py > results/2026-12-30-s44/low/pairs.txt
# The report over session 43's inputs with 0.1.43's rows
sh results/2026-12-30-s44/report/command.sh
