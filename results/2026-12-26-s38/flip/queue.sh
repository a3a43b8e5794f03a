#!/usr/bin/env bash
# The session's queued flip evals, one batch after the other (two at a time within each)
set -euo pipefail
cd "$(dirname "$0")/../../.."
D=results/2026-12-26-s38/flip
$D/run_evals.sh all results/2026-12-26-s38/flip/all/ranker_all_fp10.pt 1 all results/2026-12-26-s38/flip/all/ranker_all_fp10.pt 2 all results/2026-12-26-s38/flip/all/ranker_all_fp10.pt 3 all results/2026-12-26-s38/flip/all/ranker_all_fp10.pt 4 all results/2026-12-26-s38/flip/all/ranker_all_fp10.pt 5 all results/2026-12-26-s38/flip/all/ranker_all_fp10.pt 6 all results/2026-12-26-s38/flip/all/ranker_all_fp10.pt 0 > $D/all_runs.log 2>&1
$D/run_evals.sh r1r2 results/2026-12-26-s38/flip/r1r2/ranker_r1r2.pt 7 shipped integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt 7 r1r2 results/2026-12-26-s38/flip/r1r2/ranker_r1r2.pt 8 shipped integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt 8 r1r2 results/2026-12-26-s38/flip/r1r2/ranker_r1r2.pt 9 shipped integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt 9 r1r2 results/2026-12-26-s38/flip/r1r2/ranker_r1r2.pt 10 shipped integration/src/legmanip/checkpoints/rankers/box-flip-push__ours.pt 10 > $D/fresh_runs.log 2>&1
