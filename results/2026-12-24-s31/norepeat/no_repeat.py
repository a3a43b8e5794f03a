"""Probe: `legmanip eval` where a push that moved nothing is not tried again at once.

The policy is deterministic: when a push leaves the object where it was, the next observation is nearly the same, and
the policy commands the same push (session 31's trace: episode 10 of multi-push-random, seed 1, three pushes at 3.1 cm
from the goal, each moving the object 0.0 cm). Here, when the object cloud's centroid moved less than STILL_M (m) and
its mean goal flow changed less than STILL_M since the last decision, the pairs of the last leg at object points
within RADIUS_M (m) of the last contact are ruled out (-inf) before the reachability filter ranks the rest.
Usage: [RADIUS_M=0.02] [STILL_M=0.003] python no_repeat.py eval --task ... (legmanip's arguments)
"""
import os
import sys

import numpy as np

import legmanip.evaluate as evaluate
import pcpolicy
from legmanip.reach_filter import ReachabilityFilter, scored_maps
from pcpolicy.policy import as_observation

RADIUS_M = float(os.environ.get("RADIUS_M", "0.02"))
STILL_M = float(os.environ.get("STILL_M", "0.003"))


class NoRepeat(pcpolicy.PointCloudPolicy):
    """Scores as the wrapped policy, minus the last contact's neighbourhood when the object has not moved."""

    def __init__(self, policy):
        self.policy = policy
        self.legs = policy.legs
        self.last = None  # (centroid (3,), mean flow, contact (3,), leg index) of the last decision
        self.ruled_out_decisions = 0

    def scored_maps(self, observation):
        obs = as_observation(observation)
        scores, motions = scored_maps(self.policy, obs)
        scores = np.asarray(scores, dtype=np.float64).copy()
        if self.last is not None:
            centroid, flow, contact, leg = self.last
            still = (np.linalg.norm(obs.object_points.mean(axis=0) - centroid) < STILL_M
                     and abs(float(np.linalg.norm(obs.goal_flow, axis=1).mean()) - flow) < STILL_M)
            if still:
                near = np.linalg.norm(obs.object_points - contact, axis=1) < RADIUS_M
                trial = scores.copy()
                trial[near, leg] = -np.inf
                if np.isfinite(trial).any():
                    scores = trial
                    self.ruled_out_decisions += 1
        return scores, motions

    def remember(self, observation, action):
        obs = as_observation(observation)
        self.last = (obs.object_points.mean(axis=0), float(np.linalg.norm(obs.goal_flow, axis=1).mean()),
                     obs.object_points[action.point_index].astype(np.float64), self.legs.index(action.leg))

    def act(self, observation):
        scores, motions = self.scored_maps(observation)
        point, leg = np.unravel_index(int(np.argmax(scores)), scores.shape)
        return pcpolicy.Action(leg=self.legs[int(leg)], point_index=int(point), motion=motions[point, leg])


class Remembering(ReachabilityFilter):
    """The acting policy (the reachability filter over NoRepeat); tells NoRepeat what was acted. A subclass only so
    that eval records it as filtered, with the filter's stats."""

    def __init__(self, acting, no_repeat):  # the filter's own __init__ is not run: `acting` is one
        self.acting, self.no_repeat, self.legs = acting, no_repeat, acting.legs

    def act(self, observation):
        action = self.acting.act(observation)
        self.no_repeat.remember(observation, action)
        return action

    def stats(self):
        return self.acting.stats() | {"no_repeat_decisions": self.no_repeat.ruled_out_decisions}


_acting_stack = evaluate.acting_stack


def acting_stack(policy, method, env, **kwargs):
    stack = _acting_stack(policy, method, env, **kwargs)
    if method != "ours":
        return stack
    no_repeat = NoRepeat(stack.policy.policy)
    stack.policy.policy = no_repeat
    return evaluate.ActingStack(Remembering(stack.policy, no_repeat), stack.shield, stack.scorer, stack.reach_mask)


evaluate.acting_stack = acting_stack

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
