"""Probe: cap how steeply a push goes down. A downward push whose level part is short presses the object (or the
foot) into the floor, and friction then holds it: near the goal the bundled multi policy commands 2-6 cm pushes that
go 3-4 cm down, and the object moves 0-0.2 cm (results/2026-12-21-s23/closer/stall_trace_mpr_full.jsonl). Here every
actor motion's downward part is capped at SLOPE times its level length (motion z >= -SLOPE * |(x, y)|) before the
critic scores it; upward parts are kept. MuJoCo, episodes 0..N-1 of SEED, the bundled multi policy with its acts_with,
behind the reachability filter (as legmanip eval runs it).

    SLOPE=0.5 TASK=multi-push-fixed FIDELITY=full SEED=1 python results/2026-12-21-s23/slope/slope_cap.py 40
"""
import json
import os
import sys
from collections import Counter

import numpy as np

from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (
    bundled_acting_settings,
    bundled_checkpoint,
    make_policy,
    run_episodes,
    summarise,
    with_reach_filter,
)
from pcpolicy.policy import as_observation


class SlopeCap:
    """scored_maps: the policy's maps, with the motions' downward slope capped and re-scored by the critic."""

    def __init__(self, policy, slope):
        self.policy, self.legs, self.slope = policy, policy.legs, slope
        self.calls = self.capped = 0

    def scored_maps(self, observation):
        obs = as_observation(observation)
        scores, motions = self.policy.maps(obs)
        self.calls += 1
        floor = -self.slope * np.linalg.norm(motions[..., :2], axis=-1)
        capped = motions.copy()
        capped[..., 2] = np.maximum(motions[..., 2], floor)
        if np.array_equal(capped, motions):
            return scores, motions
        self.capped += 1
        return self.policy.critic_map_at(obs, capped), capped

    def act(self, observation):
        raise NotImplementedError("acts through the reachability filter")


task, fidelity = os.environ.get("TASK", "multi-push-fixed"), os.environ.get("FIDELITY", "full")
seed, slope, n = int(os.environ.get("SEED", "1")), float(os.environ["SLOPE"]), int(sys.argv[1])
checkpoint = os.environ.get("CKPT") or bundled_checkpoint(task, "ours")
executor, _ = bundled_acting_settings(bundled_checkpoint(task, "ours"))
env = LegManipEnv(EnvConfig(task=task, fidelity=fidelity, legs=("FL", "FR"), executor_overrides=executor,
                            task_overrides=(("object_split", "test"),) if "multi" in task else ()))
actor = SlopeCap(make_policy("ours", task, checkpoint, 0, env.executor_config.motion_scale_m), slope)
outcomes = run_episodes(env, with_reach_filter(actor, "ours", env, True), n, seed)
result = summarise(outcomes, task=task, method="ours+slope-cap", sim="mujoco", fidelity=fidelity, seed=seed,
                   checkpoint=str(checkpoint), executor_overrides=dict(executor))
result["slope_cap"] = {"slope": slope, "acts": actor.calls, "capped_acts": actor.capped}
wins, seen = Counter(o.object_name for o in outcomes if o.success), Counter(o.object_name for o in outcomes)
result["by_object"] = {k: f"{wins[k]}/{v}" for k, v in sorted(seen.items())}
print(json.dumps(result))
