"""Probe: `legmanip eval` where, once the object is within FINISH_M (mean goal flow, m) of its goal and upright,
the planning baseline's push (pcpolicy.PlanningPolicy, its default side-centre push unless FINISH_HEIGHT_M sets a
contact height) is ranked first; behind the reachability filter, an unreachable planner pair falls back to the
policy's own ranking. Usage: FINISH_M=0.06 python finish_hybrid.py eval --task ... (legmanip's arguments)
"""
import os
import sys

import numpy as np

import pcpolicy
import legmanip.evaluate as evaluate
from pcpolicy.policy import as_observation, goal_tilt_deg

FINISH_M = float(os.environ.get("FINISH_M", "0.06"))
HEIGHT = os.environ.get("FINISH_HEIGHT_M")
DOWN = float(os.environ.get("FINISH_DOWN", "0.2"))


class FinishHybrid(pcpolicy.PointCloudPolicy):
    def __init__(self, policy, motion_scale_m):
        self.policy = policy
        self.legs = policy.legs
        self.planner = pcpolicy.PlanningPolicy(legs=policy.legs, motion_scale=motion_scale_m, push_down=DOWN,
                                               contact_height=None if HEIGHT is None else float(HEIGHT))
        self.finishing = 0

    def scored_maps(self, observation):
        obs = as_observation(observation)
        scores, motions = self.policy.maps(obs)
        scores, motions = scores.astype(np.float64).copy(), motions.copy()
        mean_flow = float(np.linalg.norm(obs.goal_flow, axis=1).mean())
        if mean_flow < FINISH_M and goal_tilt_deg(obs.object_points, obs.goal_flow) < 20.0:
            action = self.planner.act(obs)
            leg = self.legs.index(action.leg)
            scores[action.point_index, leg] = np.max(scores[np.isfinite(scores)]) + 1.0
            motions[action.point_index, leg] = action.motion
            self.finishing += 1
        return scores, motions

    def act(self, observation):
        scores, motions = self.scored_maps(observation)
        point, leg = np.unravel_index(int(np.argmax(scores)), scores.shape)
        return pcpolicy.Action(leg=self.legs[int(leg)], point_index=int(point), motion=motions[point, leg])

    def critic_map(self, observation):
        return self.policy.critic_map(observation)


_make_policy = evaluate.make_policy


def make_policy(method, task, checkpoint, seed, motion_scale_m):
    policy = _make_policy(method, task, checkpoint, seed, motion_scale_m)
    return FinishHybrid(policy, motion_scale_m) if method == "ours" else policy


evaluate.make_policy = make_policy

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
