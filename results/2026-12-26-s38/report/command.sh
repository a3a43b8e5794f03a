#!/bin/sh
# Regenerates the full table: session 28's inputs (results/2026-12-22-s28/report/command.sh) plus the rows of the
# bundled rankers at seed 0, as legmanip 0.1.38's default acting path runs box-flip-push and multi-push-random
# (the flip with the 10-member ranker shipped in legmanip 0.1.38, both simulators, and multi-push-random in MuJoCo:
# run on that path today, results/2026-12-26-s38/default/; multi-push-random in PyBullet: session 35's
# `--rerank bundled` run of the same ranker, which the default path reproduces). Reranked rows are labelled
# "(reranked RANKER)".
set -e
inputs=$(results/2026-12-21-s22/report/inputs.sh | grep -v '^results/2026-12-21-s22/full/multi-push-')
r=results/2026-12-21-s25/recheck
s27=results/2026-12-22-s27/registration
s28=results/2026-12-22-s28/tracking
.venv/bin/legmanip report $inputs results/2026-12-21-s24/full/*.json results/2026-12-21-s25/full/*.json \
  $r/box-push-random__planning__mujoco.json $r/box-push-random__ours__right.json \
  $r/box-push-random__ours-left-leg__right.json results/2026-12-18-s19/standoff/bpr_planning_full40_standoff0.023.json \
  $s27/*_ours_reg_*.json $s28/*_ours_tracking_*_seed0_full40.json \
  results/2026-12-26-s38/default/box-flip-push_seed0_shipped10.json \
  results/2026-12-26-s38/default/box-flip-push_pybullet_seed0_shipped10.json \
  results/2026-12-26-s38/default/multi-push-random_seed0.json \
  results/2026-12-24-s35/pybullet/rerank_multi-push-random_seed0.json \
  --out "${OUT:-results/2026-12-26-s38/report}"
