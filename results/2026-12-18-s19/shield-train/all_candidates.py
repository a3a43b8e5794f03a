"""Probe: does testing every allowed pair, not only the top 64, find reachable pushes at the steps the
reachability filter gives up on? box-flip-push, proxy, crouch 5 cm, under the tip shield, episodes 0..N-1 of seed 0.

    CHECKPOINT=runs/shield/policies/policy_0003000.pt MAX=100000 python results/2026-12-18-s19/shield-train/all_candidates.py 40
"""
import json
import os
import sys

from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, run_episodes, summarise
from legmanip.reach_filter import ReachabilityFilter
from legmanip.tip_shield import TipShield

n = int(sys.argv[1])
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", 0.05),)))
policy = TipShield(make_policy("ours", "box-flip-push", os.environ.get("CHECKPOINT") or None, 0,
                               env.executor_config.motion_scale_m))
policy = ReachabilityFilter(policy, env, max_candidates=int(os.environ.get("MAX", "64")))
result = summarise(run_episodes(env, policy, n, 0), reach_filter_stats=policy.stats(), tip_shield=policy.policy.stats())
result.pop("per_episode")
print(json.dumps(result | {"max_candidates": policy.max_candidates, "checkpoint": os.environ.get("CHECKPOINT")}))
