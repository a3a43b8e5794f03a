#!/usr/bin/env bash
# Runs widen_probe.py on box-flip-push (the default acting path: the bundled flip ranker) for the given seeds, two at
# a time. Usage: WIDEN=0|1 run.sh NAME SEED [SEED ...]; writes NAME_seedSEED.json and .log (the counts: last line)
set -euo pipefail
cd "$(dirname "$0")/../../../.."
export OMP_NUM_THREADS=1
D=results/2026-12-26-s38/flip/widen
name=$1; shift
run() {
  .venv/bin/python $D/widen_probe.py eval --task box-flip-push --method ours --episodes 40 --seed "$1" \
    --out $D/${name}_seed$1.json > /dev/null 2> $D/${name}_seed$1.log
}
seeds=("$@")
for ((i = 0; i < ${#seeds[@]}; i += 2)); do
  run "${seeds[i]}" &
  if [ $((i + 1)) -lt ${#seeds[@]} ]; then run "${seeds[i + 1]}" & fi
  wait
done
