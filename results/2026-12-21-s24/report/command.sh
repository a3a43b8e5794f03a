#!/bin/sh
# Regenerates this report: session 22's inputs (results/2026-12-21-s22/report/command.sh), without session 22's four
# rows of its multi policy (run through the bundled name, which now belongs to the session-24 policy; they stay in
# results/2026-12-21-s22/full/), plus session 24's bundled rows of the new multi policy.
set -e
inputs=""
for dir in results/2026-12-13-s3 results/2026-12-14-s4 results/2026-12-14-s5 results/2026-12-16-s6 results/2026-12-16-s7 \
    results/2026-12-16-s9 results/2026-12-16-s11 results/2026-12-16-s12 results/2026-12-16-s13; do
  for f in $dir/*.json; do
    case $f in results/2026-12-16-s9/multi-push-*__ours__pybullet.json) ;; *) inputs="$inputs $f" ;; esac
  done
done
for f in results/2026-12-18-s20/full/*.json; do
  case $f in results/2026-12-18-s20/full/multi-push-*__ours__*.json) ;; *) inputs="$inputs $f" ;; esac
done
s19=""
for f in results/2026-12-18-s19/full/*.json; do
  case $f in results/2026-12-18-s19/full/box-flip-push__ours__*.json) ;; *) s19="$s19 $f" ;; esac
done
.venv/bin/legmanip report $inputs results/2026-12-17-s16/flip-run/flip_lowpush_3200_full40.json \
  results/2026-12-17-s17/crouch/planning_full40_crouch5.json $s19 \
  results/2026-12-21-s22/full/box-flip-push__ours__*.json results/2026-12-21-s24/full/*.json \
  --out results/2026-12-21-s24/report
