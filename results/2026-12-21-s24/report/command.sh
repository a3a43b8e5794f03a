#!/bin/sh
# Regenerates this report: session 22's inputs (results/2026-12-21-s22/report/inputs.sh), without session 22's four
# rows of its multi policy (run through the bundled name, which now belongs to the session-24 policy; they stay in
# results/2026-12-21-s22/full/), plus session 24's bundled rows of the new multi policy.
set -e
inputs=$(results/2026-12-21-s22/report/inputs.sh | grep -v '^results/2026-12-21-s22/full/multi-push-')
.venv/bin/legmanip report $inputs results/2026-12-21-s24/full/*.json --out "${OUT:-results/2026-12-21-s24/report}"
