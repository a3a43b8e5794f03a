#!/usr/bin/env bash
# legctl bench, this session's legctl (0.1.9) against e3653ef's (0.1.8, a worktree at /tmp/wt32), alternately:
# the controller tick (the gains now read from the config every tick), the proxy tick and the MPC solve.
cd /work/main
k='import sys,json; d=json.loads(sys.stdin.read()); print({x: d[x] for x in ("controller_step_us", "controller_step_cpu_us", "proxy_tick_us", "proxy_phase_us", "impedance_us", "mpc_solve_ms")})'
head() { OMP_NUM_THREADS=1 .venv/bin/python -m legctl bench --json 2>/dev/null | .venv/bin/python -c "$k"; }
base() { (cd /tmp && PYTHONPATH=/tmp/wt32/packages/legctl/src OMP_NUM_THREADS=1 /work/main/.venv/bin/python -c "import legctl,sys; assert legctl.__version__=='0.1.8', legctl.__file__; from legctl.bench import main; sys.exit(main(['bench','--json']))" 2>/dev/null | /work/main/.venv/bin/python -c "$k"); }
for who in head base base head; do echo "$who $(date +%T) load $(cut -d' ' -f1 /proc/loadavg)"; $who; done
