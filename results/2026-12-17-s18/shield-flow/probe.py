"""Probe: TipShield with the flow baseline's motions. Once the goal face is up, the shipped flip policy's critic
scores, at object points at most 3.5 cm above the cloud's lowest point, the goal flow there made level (/ 0.12 m,
clipped to [-1, 1]) instead of its actor's motion made level. Proxy, MuJoCo, crouch 5 cm, episodes 0..N-1 of seed 0
behind the reachability filter, as results/2026-12-17-s17/crouch/flip_stage_ours.py runs them.

    python results/2026-12-17-s18/shield-flow/probe.py N
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.flow import residual_tilt_deg
from legmanip.tasks import episodes
from legmanip.tip_shield import TipShield
from pcpolicy.policy import as_observation


class FlowMotionShield(TipShield):
    def scored_maps(self, observation):
        obs = as_observation(observation)
        scores, motions = self.policy.maps(obs)
        self.last_shielded = pcpolicy.goal_tilt_deg(obs.object_points, obs.goal_flow) <= self.tilt_deg
        if not self.last_shielded:
            return scores, motions
        level = np.clip(obs.goal_flow / 0.12, -1.0, 1.0)
        level[:, 2] = 0.0
        level = np.repeat(level[:, None, :], len(self.legs), axis=1).astype(np.float32)
        scores = self.policy.critic_map_at(obs, level).astype(np.float64)
        height = obs.object_points[:, 2] - obs.object_points[:, 2].min()
        scores[height > self.max_contact_height_m] = -np.inf
        return scores, level


n = int(sys.argv[1])
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", 0.05),)))
policy = with_reach_filter(FlowMotionShield(make_policy("ours", "box-flip-push", None, 0,
                                                        env.executor_config.motion_scale_m)), "ours", env, True)
for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    tilts, flows, unreachable, done = [], [], 0, info["is_success"]
    while not done:
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(
            policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs))
        tilts.append(round(residual_tilt_deg(obs["object_points"], obs["goal_flow"]), 0))
        flows.append(round(100 * info["mean_flow_m"], 1))
        unreachable += int(info["unreachable"])
        done = term or trunc or info["fell"]
    print(json.dumps({"episode": i, "success": bool(info["is_success"]), "tilt_deg": tilts, "flow_cm": flows,
                      "unreachable": unreachable, "fell": bool(info["fell"])}), flush=True)
