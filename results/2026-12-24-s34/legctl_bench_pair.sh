#!/usr/bin/env bash
# legctl bench, this checkout against a base tree, alternately, from /tmp: MPC medians (ms), controller step and proxy tick (us)
set -euo pipefail
head=/work/main; base=$1; py=$head/.venv/bin/python
run() { (cd /tmp && PYTHONPATH=$1/packages/legctl/src OMP_NUM_THREADS=1 "$py" -m legctl bench --json 2>/dev/null > /tmp/lb_$2.json; "$py" -c "
import json; d=json.load(open('/tmp/lb_$2.json')); m=d['mpc_solve_ms']
print('$2', 'load', open('/proc/loadavg').read().split()[0], 'mpc stand/three/trot', *(round(m[k]['median'],3) for k in ('stand','three_leg','trot')),
      'controller_step_us', round(d['controller_step_us'],1), 'proxy_tick_us', round(d['proxy_tick_us'],2))"); }
for i in ${ORDER:-1 2}; do if (( i % 2 )); then run $head head; run $base base; else run $base base; run $head head; fi; done
