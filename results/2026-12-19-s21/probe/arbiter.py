"""Probe: the critic as arbiter between the actor's motion and another proposal, on the proxy screen.

For each (object point, leg) the learned critic scores the actor map's motion; PROPOSAL adds candidates it also
scores, and the pair keeps whichever it values higher (the reachability filter then ranks as in `legmanip eval`):
  planner: the planning baseline's one (point, leg, motion);
  flow:    the goal flow at every point (as the flow baseline's motion);
  none:    the shipped policy as it is.
MuJoCo, episodes 0..N-1 of seed 0, the bundled multi policy and its acts_with (contact standoff).

    PROPOSAL=planner TASK=multi-push-fixed FIDELITY=proxy python results/2026-12-19-s21/probe/arbiter.py 40
"""
import json
import os
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (bundled_acting_settings, bundled_checkpoint, make_policy, run_episodes,
                               summarise, with_reach_filter)
from pcpolicy.policy import as_observation


class Arbiter:
    """scored_maps: per pair the higher-valued of the actor's motion and the proposal's."""

    def __init__(self, policy, proposal, motion_scale_m):
        self.policy, self.proposal, self.legs = policy, proposal, policy.legs
        self.planner = pcpolicy.PlanningPolicy(legs=policy.legs, motion_scale=motion_scale_m)
        self.motion_scale_m = motion_scale_m
        self.taken = self.calls = 0

    def scored_maps(self, observation):
        obs = as_observation(observation)
        scores, motions = self.policy.maps(obs)
        self.calls += 1
        if self.proposal == "none":
            return scores, motions
        if self.proposal == "planner":
            action = self.planner.act(obs)
            leg = self.legs.index(action.leg)
            candidate = motions.copy()
            candidate[action.point_index, leg] = action.motion
            q = self.policy.critic_map_at(obs, candidate)
            better = np.zeros_like(scores, dtype=bool)
            better[action.point_index, leg] = q[action.point_index, leg] > scores[action.point_index, leg]
        else:
            candidate = np.repeat(np.clip(obs.goal_flow / self.motion_scale_m, -1, 1)[:, None, :], len(self.legs),
                                  axis=1).astype(np.float32)
            q = self.policy.critic_map_at(obs, candidate)
            better = q > scores
        scores = np.where(better, q, scores)
        motions = np.where(better[..., None], candidate, motions)
        top_after = np.unravel_index(np.argmax(scores), scores.shape)
        self.taken += int(better[top_after])
        return scores, motions

    def act(self, observation):
        raise NotImplementedError("acts through the reachability filter")


task, fidelity = os.environ.get("TASK", "multi-push-fixed"), os.environ.get("FIDELITY", "proxy")
proposal = os.environ.get("PROPOSAL", "planner")
n = int(sys.argv[1])
checkpoint = os.environ.get("CKPT") or bundled_checkpoint(task, "ours")
executor, _ = bundled_acting_settings(bundled_checkpoint(task, "ours"))
env = LegManipEnv(EnvConfig(task=task, fidelity=fidelity, legs=("FL", "FR"), executor_overrides=executor,
                            task_overrides=(("object_split", "test"),)))
arbiter = Arbiter(make_policy("ours", task, checkpoint, 0, env.executor_config.motion_scale_m), proposal,
                  env.executor_config.motion_scale_m)
outcomes = run_episodes(env, with_reach_filter(arbiter, "ours", env, True), n, 0)
result = summarise(outcomes, task=task, method="ours+" + proposal, sim="mujoco", fidelity=fidelity, seed=0)
result["arbiter"] = {"proposal": proposal, "acts": arbiter.calls, "proposal_on_top": arbiter.taken}
print(json.dumps(result))
