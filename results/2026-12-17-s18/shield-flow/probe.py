"""Probe: TipShield with the flow baseline's motions. Once the goal face is up, the shipped flip policy's critic
scores, at object points at most 3.5 cm above the cloud's lowest point, the goal flow there made level (/ 0.12 m,
clipped to [-1, 1]) instead of its actor's motion made level. Proxy, MuJoCo, crouch 5 cm, episodes 0..N-1 of seed 0
behind the reachability filter, as results/2026-12-17-s17/crouch/flip_stage_ours.py runs them.

    python results/2026-12-17-s18/shield-flow/probe.py N
"""

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import trace_episode  # noqa: E402

import pcpolicy  # noqa: E402
from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import make_policy, with_reach_filter  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402
from legmanip.tip_shield import TipShield  # noqa: E402
from pcpolicy.policy import as_observation  # noqa: E402


class FlowMotionShield(TipShield):
    def scored_maps(self, observation):
        obs = as_observation(observation)
        self.last_shielded = pcpolicy.goal_tilt_deg(obs.object_points, obs.goal_flow) <= self.tilt_deg
        if not self.last_shielded:
            return self.policy.maps(obs)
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
    print(json.dumps(trace_episode(env, policy, i, episode)), flush=True)
