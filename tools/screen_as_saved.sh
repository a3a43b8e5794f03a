#!/usr/bin/env bash
# Screens a training run's policies as training saves them: for each STEP, waits for RUN/policies/policy_STEP.pt,
# then runs tools/screen_full.sh on each TASK (comma-separated, two or more at once):
#   [SEED=1] [EPISODES=40] [OUT=DIR] [ACTING="FLAGS"] tools/screen_as_saved.sh TASKS NAME RUN STEP...
# writes OUT/NAME_STEP_TASK_seedSEED_fullEPISODES.json (SEED, EPISODES, OUT and ACTING as tools/screen_full.sh reads
# them).
set -euo pipefail
tasks=${1:?usage: tools/screen_as_saved.sh TASKS NAME RUN STEP...}
name=${2:?usage: tools/screen_as_saved.sh TASKS NAME RUN STEP...}
run=${3:?usage: tools/screen_as_saved.sh TASKS NAME RUN STEP...}
shift 3
here=$(dirname "$0")
IFS=, read -ra task_list <<< "$tasks"
for step in "$@"; do
  pt=$run/policies/policy_$(printf %07d "$step").pt
  while [ ! -s "$pt" ]; do sleep 20; done
  sleep 5  # torch.save writes the file in place: let it finish
  for task in "${task_list[@]}"; do
    "$here/screen_full.sh" "$task" "${name}_$step" "$pt" &
  done
  wait
done
