#!/usr/bin/env bash
cd /work/main
k='import sys,json; d=json.loads(sys.stdin.read()); print({x: d[x] for x in d if x.startswith(("reachable","ik_"))})'
head() { OMP_NUM_THREADS=1 .venv/bin/python -m legctl bench --json 2>/dev/null | .venv/bin/python -c "$k"; }
base() { (cd /tmp && PYTHONPATH=/tmp/wt31/packages/legctl/src OMP_NUM_THREADS=1 /work/main/.venv/bin/python -c "import legctl,sys; assert legctl.__version__=='0.1.7', legctl.__file__; from legctl.bench import main; sys.exit(main(['bench','--json']))" 2>/dev/null | /work/main/.venv/bin/python -c "$k"); }
for who in head base base head; do echo "$who $(date +%T) load $(cut -d' ' -f1 /proc/loadavg)"; $who; done
