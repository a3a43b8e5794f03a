#!/bin/sh
# Prints this report's input files, one per line: session 20's inputs, without session 20's four rows of its multi
# policy and session 19's MuJoCo row of its flip policy (run through the bundled names, which now belong to the
# session-22 policies; they stay in results/2026-12-18-s20/full/ and results/2026-12-18-s19/full/), plus session 22's
# bundled rows. Later reports start from it (results/2026-12-21-s24/report/command.sh).
for dir in results/2026-12-13-s3 results/2026-12-14-s4 results/2026-12-14-s5 results/2026-12-16-s6 results/2026-12-16-s7 \
    results/2026-12-16-s9 results/2026-12-16-s11 results/2026-12-16-s12 results/2026-12-16-s13; do
  for f in $dir/*.json; do
    case $f in results/2026-12-16-s9/multi-push-*__ours__pybullet.json) ;; *) echo "$f" ;; esac
  done
done
for f in results/2026-12-18-s20/full/*.json; do
  case $f in results/2026-12-18-s20/full/multi-push-*__ours__*.json) ;; *) echo "$f" ;; esac
done
echo results/2026-12-17-s16/flip-run/flip_lowpush_3200_full40.json
echo results/2026-12-17-s17/crouch/planning_full40_crouch5.json
for f in results/2026-12-18-s19/full/*.json; do
  case $f in results/2026-12-18-s19/full/box-flip-push__ours__*.json) ;; *) echo "$f" ;; esac
done
for f in results/2026-12-21-s22/full/*.json; do echo "$f"; done
