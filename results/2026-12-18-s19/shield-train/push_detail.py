"""Probe: one episode's pushes in detail (closer_first.py's setting; FLOW=1 for the goal-flow motions): per step the
leg, the contact point relative to the object cloud's centre (cm, robot frame), the motion, the goal flow there (cm)
and the object's displacement (cm, robot frame before the step).

    FLOW=1 CHECKPOINT=runs/shield/policies/policy_0003000.pt python results/2026-12-18-s19/shield-train/push_detail.py EPISODE
"""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
index = int(sys.argv[1])
sys.argv = sys.argv[:1] + ["0"]
from closer_first import env, policy  # noqa: E402

import pcpolicy  # noqa: E402
from legmanip.evaluate import reset_seed  # noqa: E402
from legmanip.geometry import quat_to_matrix  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402

episode = episodes(env.task, index + 1, 0)[index]
obs, info = env.reset(seed=reset_seed(0, index), options={"episode": episode})
done = info["is_success"]
while not done:
    observation = pcpolicy.Observation.from_dict(obs)
    action = policy.act(observation)
    observation = env._observation  # closer-first may have moved the robot and observed again
    state = env.scene.sim.state()
    rotation = quat_to_matrix(state.base_quat)
    before = rotation.T @ (env.scene.object_pose()[:3, 3] - state.base_pos)
    centre = observation.object_points.mean(axis=0)
    point = observation.object_points[action.point_index]
    obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
    after = rotation.T @ (env.scene.object_pose()[:3, 3] - state.base_pos)
    done = term or trunc or info["fell"]
    print(json.dumps({"leg": action.leg, "contact_rel_cm": np.round(100 * (point - centre), 1).tolist(),
                      "contact_height_cm": round(100 * float(point[2] - observation.object_points[:, 2].min()), 1),
                      "motion": np.round(action.motion, 2).tolist(),
                      "flow_cm": np.round(100 * observation.goal_flow[action.point_index], 1).tolist(),
                      "moved_cm": np.round(100 * (after - before), 1).tolist(),
                      "mean_flow_cm": round(100 * info["mean_flow_m"], 1), "unreachable": bool(info["unreachable"])}))
