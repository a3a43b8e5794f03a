#!/usr/bin/env bash
# Benchmarks this checkout against another tree of the repo (a `git worktree add` of the base commit), alternately,
# so that the machine's drift falls on both: one JSON line per run, `legmanip bench --json`, labelled by tree.
#   [PAIRS=3] [STEPS=8] [UPDATES=10] tools/bench_pair.sh BASE_TREE
# Each run starts in /tmp, so that neither tree's folder is on sys.path, with that tree's five package sources first
# on PYTHONPATH (this checkout's venv supplies everything else). Several sessions' results/ folders kept their own
# copy of such a script; this is the one to use.
set -euo pipefail
base=$(cd "${1:?usage: tools/bench_pair.sh BASE_TREE}" && pwd)
head=$(cd "$(dirname "$0")/.." && pwd)
py=$head/.venv/bin/python
[ -x "$py" ] || py=$(command -v python)
run() {
  local tree=$1 path=""
  for src in packages/legsim/src packages/legctl/src packages/ptreg/src packages/pcpolicy/src integration/src; do
    path=$path${path:+:}$tree/$src
  done
  (cd /tmp && PYTHONPATH=$path OMP_NUM_THREADS=1 "$py" -c "import sys; from legmanip.cli import main; sys.exit(main(
      ['bench', '--json', '--steps', '${STEPS:-8}', '--updates', '${UPDATES:-10}']))" 2>/dev/null | tail -1 |
    "$py" -c "import json, sys; print(json.dumps({'tree': '$2', 'commit': '$(git -C "$tree" rev-parse --short HEAD)',
      'load': open('/proc/loadavg').read().split()[0]} | json.loads(sys.stdin.read())))")
}
for i in $(seq "${PAIRS:-3}"); do
  if (( i % 2 )); then run "$head" head; run "$base" base; else run "$base" base; run "$head" head; fi
done
