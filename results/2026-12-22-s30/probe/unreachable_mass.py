"""How much of a policy's location distribution, softmax(Q/β) over (point, leg), lies on pairs the leg cannot reach.

The TD target and the actor loss weigh every pair by it; eval acts only on reachable ones. Episodes of
multi-push-fixed (held-out objects, full fidelity, MuJoCo, the standoff) are played by the first policy given, behind
the reachability filter as eval acts; at every observation, for each policy given: the unreachable share of the
softmax mass, and whether the argmax pair is reachable. All policies are scored on the same observations.
  python results/2026-12-22-s30/probe/unreachable_mass.py EPISODES SEED NAME=PT...
"""

import json
import sys

import numpy as np
import torch

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.reach_filter import ReachabilityFilter
from pcpolicy.maps import location_probabilities

episodes, seed = int(sys.argv[1]), int(sys.argv[2])
policies = {name: pcpolicy.Policy.from_checkpoint(path) for name, path in (a.split("=", 1) for a in sys.argv[3:])}
env = LegManipEnv(EnvConfig(task="multi-push-fixed", fidelity="full", legs=("FL", "FR"),
                            task_overrides=(("object_split", "test"),),
                            executor_overrides=(("contact_standoff_m", 0.023),)))
rows = {name: [] for name in policies}
actor = ReachabilityFilter(next(iter(policies.values())), env)
for episode in range(episodes):
    obs, _ = env.reset(seed=seed * 1000 + episode)
    done, step = False, 0
    while not done:
        observation = pcpolicy.Observation.from_dict(obs)
        for name, policy in policies.items():
            q, motions = policy.maps(observation)
            reachable = np.stack([env.reachable_actions(leg, np.arange(q.shape[0]), motions[:, j])
                                  for j, leg in enumerate(policy.legs)], axis=1)
            beta = 0.05 if len(policy.legs) == 2 else 0.1
            mass = location_probabilities(torch.as_tensor(q[None]), beta)[0].numpy().reshape(q.shape)
            top = np.unravel_index(np.argmax(q), q.shape)
            rows[name].append({"episode": episode, "step": step, "unreachable_mass": float(mass[~reachable].sum()),
                               "unreachable_pairs": int((~reachable).sum()),
                               "argmax_reachable": bool(reachable[top])})
        action = pcpolicy.spaces.encode_action(actor.act(observation), env.config.legs)
        obs, _, terminated, truncated, _ = env.step(action)
        done, step = terminated or truncated, step + 1
env.close()
for name, items in rows.items():
    print(json.dumps({"policy": name, "observations": len(items),
                      "mean_unreachable_mass": round(float(np.mean([r["unreachable_mass"] for r in items])), 3),
                      "argmax_reachable": sum(r["argmax_reachable"] for r in items),
                      "with_unreachable_pairs": sum(r["unreachable_pairs"] > 0 for r in items),
                      "mean_unreachable_pairs": round(float(np.mean([r["unreachable_pairs"] for r in items])), 1)}))
print(json.dumps(rows))
