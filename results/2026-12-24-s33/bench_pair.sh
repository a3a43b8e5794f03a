#!/usr/bin/env bash
# head vs base (94332fd), alternating order; prints one JSON line each
cd /work/main
run_head() { OMP_NUM_THREADS=1 .venv/bin/python -m legmanip bench --json --steps 4 --updates 10 2>/dev/null | tail -1; }
run_base() { (cd /tmp/wt33 && PYTHONPATH=/tmp/wt33/integration/src:/tmp/wt33/packages/pcpolicy/src:/tmp/wt33/packages/legctl/src OMP_NUM_THREADS=1 /work/main/.venv/bin/python -c "import sys; from legmanip.cli import main; sys.exit(main(['bench','--json','--steps','4','--updates','10']))" 2>/dev/null | tail -1); }
echo "head $(date +%T) $(cat /proc/loadavg | cut -d' ' -f1)"; run_head
echo "base $(date +%T) $(cat /proc/loadavg | cut -d' ' -f1)"; run_base
echo "base $(date +%T) $(cat /proc/loadavg | cut -d' ' -f1)"; run_base
echo "head $(date +%T) $(cat /proc/loadavg | cut -d' ' -f1)"; run_head
