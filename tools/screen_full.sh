#!/usr/bin/env bash
# Screens a candidate policy at full fidelity in MuJoCo on one task, acting with what the task's bundled policy
# acts with (its record's acts_with), so a fine-tune of that policy is measured as it would ship:
#   [SEED=1] [EPISODES=40] [OUT=DIR] [ACTING="FLAGS"] tools/screen_full.sh TASK NAME [PT]   (no PT: the bundled policy)
# ACTING fixes the acting flags instead (e.g. "--executor contact_standoff_m=0.023"), for a screen that must run as
# it was first run whatever the bundled policy becomes. The bundled ranker acts only where ACTING
# names it (--rerank ...). Seed 1 by default, as seed 0 is kept for the report. Writes
# OUT/NAME_TASK_seedSEED_fullEPISODES.json (OUT defaults to runs/screens).
# PROBE=FILE.py runs `python FILE.py eval ...` instead of `legmanip eval ...`: a probe script that changes how the
# policy acts (e.g. results/2026-12-21-s26/finish/finish_hybrid.py) and then calls legmanip's CLI with its arguments.
# A probe that only constrains the critic map needs no script: pass ACTING="... --map-constraint MODULE:FACTORY
# --map-constraint-set NAME=VALUE" (legmanip.map_constraints).
set -euo pipefail
task=${1:?usage: tools/screen_full.sh TASK NAME [PT]}
name=${2:?usage: tools/screen_full.sh TASK NAME [PT]}
seed=${SEED:-1}
episodes=${EPISODES:-40}
out=${OUT:-runs/screens}
mkdir -p "$out"
bin=.venv/bin
[ -x "$bin/python" ] || bin=$(dirname "$(command -v python)")
py=$bin/python
if [ -n "${ACTING+set}" ]; then
  read -ra acting <<< "$ACTING"
else
  # The bundled policy's acting settings as eval flags, one per line.
  mapfile -t acting < <("$py" - "$task" <<'PY'
import sys
from legmanip.evaluate import bundled_acting_settings, bundled_checkpoint
executor, tip_shield = bundled_acting_settings(bundled_checkpoint(sys.argv[1], "ours"))
for key, value in executor:
    print("--executor"); print(f"{key}={value}")
if tip_shield:
    print("--tip-shield")
PY
)
fi
# A policy screen: the bundled policy's ranker (fitted to its candidates alone) stays off unless ACTING names one,
# so that the bundled policy and a candidate are compared on the same footing.
if [[ " ${acting[*]} " != *" --rerank "* ]]; then acting+=(--rerank none); fi
ckpt=()
if [ -n "${3:-}" ]; then ckpt=(--checkpoint "$3"); fi
runner=("$bin/legmanip")
if [ -n "${PROBE:-}" ]; then runner=("$py" "$PROBE"); fi
OMP_NUM_THREADS=1 "${runner[@]}" eval --task "$task" --method ours --sim mujoco --fidelity full \
  --episodes "$episodes" --seed "$seed" --json "${acting[@]}" "${ckpt[@]}" \
  --out "$out/${name}_${task}_seed${seed}_full${episodes}.json" > /dev/null
