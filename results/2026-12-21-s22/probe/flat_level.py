"""Probe: level pushes for flat objects. Where the object cloud is at most FLAT_M high (default 0.03 m; the lowest
training object is 3.8 cm, the foot a 2.3 cm sphere), the actor's motions lose their vertical part before the critic
scores them, and with TOP_M only points within TOP_M of the cloud's top are allowed (a downward push on an object lower than the foot presses it into the floor: session 21's blob076
stalls); taller objects act as shipped. MuJoCo, episodes 0..N-1 of SEED, the bundled multi policy and its acts_with.

    FLAT_M=0.03 [TOP_M=0.005] TASK=multi-push-fixed FIDELITY=proxy SEED=0 python results/2026-12-21-s22/probe/flat_level.py 40
"""
import json
import os
import sys
from collections import Counter

import numpy as np

from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (bundled_acting_settings, bundled_checkpoint, make_policy, run_episodes,
                               summarise, with_reach_filter)
from pcpolicy.policy import as_observation


class FlatLevel:
    """scored_maps: the policy's maps, with level motions re-scored by the critic for flat objects."""

    def __init__(self, policy, flat_m, top_m=None):
        self.policy, self.legs, self.flat_m, self.top_m = policy, policy.legs, flat_m, top_m
        self.calls = self.levelled = 0

    def scored_maps(self, observation):
        obs = as_observation(observation)
        scores, motions = self.policy.maps(obs)
        self.calls += 1
        if np.ptp(obs.object_points[:, 2]) > self.flat_m:
            return scores, motions
        self.levelled += 1
        level = motions.copy()
        level[..., 2] = 0.0
        scores = self.policy.critic_map_at(obs, level)
        if self.top_m is not None:  # a sphere on the floor meets an object lower than its radius at the top edge
            z = obs.object_points[:, 2]
            scores = np.where((z >= z.max() - self.top_m)[:, None], scores, -np.inf)
        return scores, level

    def act(self, observation):
        raise NotImplementedError("acts through the reachability filter")


task, fidelity = os.environ.get("TASK", "multi-push-fixed"), os.environ.get("FIDELITY", "proxy")
seed, flat_m, n = int(os.environ.get("SEED", "0")), float(os.environ.get("FLAT_M", "0.03")), int(sys.argv[1])
checkpoint = os.environ.get("CKPT") or bundled_checkpoint(task, "ours")
executor, _ = bundled_acting_settings(bundled_checkpoint(task, "ours"))
env = LegManipEnv(EnvConfig(task=task, fidelity=fidelity, legs=("FL", "FR"), executor_overrides=executor,
                            task_overrides=(("object_split", "test"),)))
top_m = float(os.environ["TOP_M"]) if os.environ.get("TOP_M") else None
actor = FlatLevel(make_policy("ours", task, checkpoint, 0, env.executor_config.motion_scale_m), flat_m, top_m)
outcomes = run_episodes(env, with_reach_filter(actor, "ours", env, True), n, seed)
result = summarise(outcomes, task=task, method="ours+flat-level", sim="mujoco", fidelity=fidelity, seed=seed)
result["flat_level"] = {"flat_m": flat_m, "top_m": top_m, "acts": actor.calls, "levelled": actor.levelled}
wins, seen = Counter(o.object_name for o in outcomes if o.success), Counter(o.object_name for o in outcomes)
result["by_object"] = {k: f"{wins[k]}/{v}" for k, v in sorted(seen.items())}
print(json.dumps(result))
