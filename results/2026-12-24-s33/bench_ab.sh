#!/usr/bin/env bash
# $1: root for integration/src, $2: root for pcpolicy/src
PYTHONPATH=$1/integration/src:$2/packages/pcpolicy/src:/tmp/wt33/packages/legctl/src OMP_NUM_THREADS=1 /work/main/.venv/bin/python -c "import sys; from legmanip.cli import main; sys.exit(main(['bench','--json','--steps','8','--updates','10']))" 2>/dev/null | tail -1 | /work/main/.venv/bin/python -c "
import sys,json
d=json.loads(sys.stdin.read()); print('$1 $2 full', d['full']['s_per_env_step'], 'proxy', d['proxy']['s_per_env_step'], 'upd/s', d['training']['critic_updates_per_s'])"
