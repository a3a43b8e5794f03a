"""Times HybridTD3.critic_update with the prior margin term on, 400 + 400 points, batch 64, half the batch the
prior's (as --prior-fraction 0.5 fills it). Run once per pcpolicy tree (PYTHONPATH=<tree>/packages/pcpolicy/src).

    python results/2026-12-17-s18/margin-pass/time_critic_update.py REPEATS
"""
import dataclasses
import json
import sys
import time

import torch

import pcpolicy
from pcpolicy import HybridTD3, PlanningPolicy, default_config
from pcpolicy.testing import make_push_vec_env, tiny_env_config

torch.set_num_threads(1)
env_config = dataclasses.replace(tiny_env_config(), n_object=400, n_background=400)
config = default_config(legs=env_config.legs, n_object=400, n_background=400, learning_starts=1000,
                        buffer_size=500, batch_size=64)
model = HybridTD3("PointCloudPolicy", make_push_vec_env(1, env_config, seed=0), config, seed=0)
model.behaviour_prior, model.prior_fraction = PlanningPolicy(legs=config.legs), 0.5
model.learn(96)
model.prior_margin_weight, model.prior_margin = 1.0, 0.1
torch.manual_seed(0)
batches = [model.replay_buffer.sample(64) for _ in range(4)]
model.critic_update(batches[0])  # warm-up
times = []
for r in range(int(sys.argv[1])):
    start = time.perf_counter()
    model.critic_update(batches[r % 4])
    times.append(time.perf_counter() - start)
times.sort()
print(json.dumps({"pcpolicy": pcpolicy.__file__, "prior_rows": [int(b.from_prior.sum()) for b in batches],
                  "median_ms": round(1000 * times[len(times) // 2], 1), "min_ms": round(1000 * times[0], 1)}))
