#!/usr/bin/env bash
# Runs the eval cells of the results table, two at a time (one per core), writing JSON to $OUT (default
# runs/evals). Usage: tools/eval_table.sh CHECKPOINT [EPISODES] [SEED]
# Each cell is `legmanip eval ... --json --out $OUT/<task>__<method>__<sim>__<fidelity>.json`; a cell whose
# JSON exists is skipped, so an interrupted table resumes where it stopped.
set -euo pipefail
checkpoint=${1:?usage: tools/eval_table.sh CHECKPOINT [EPISODES] [SEED]}
episodes=${2:-40}
seed=${3:-0}
out=${OUT:-runs/evals}
mkdir -p "$out"

cell() {  # task method sim fidelity [extra args...]
  local task=$1 method=$2 sim=$3 fidelity=$4; shift 4
  local file="$out/${task}__${method}__${sim}__${fidelity}.json"
  if [ -s "$file" ]; then echo "have $file"; return; fi
  local ckpt=()
  if [ "$method" != planning ]; then ckpt=(--checkpoint "$checkpoint"); fi
  legmanip eval --task "$task" --method "$method" --sim "$sim" --fidelity "$fidelity" --episodes "$episodes" \
    --seed "$seed" "${ckpt[@]}" --json --out "$file.tmp" "$@" > /dev/null && mv "$file.tmp" "$file"
  echo "wrote $file"
}

# Two cells at a time, the ones the targets need first.
cell box-push-random ours mujoco full &
cell box-push-random ours pybullet full &
wait
cell box-push-random ours mujoco proxy &
cell box-push-random planning mujoco full &
wait
cell box-push-fixed ours mujoco full &
cell box-push-fixed planning mujoco full &
wait
