"""Probe: what the bundled multi policy does in the episodes where the object stops short of its goal. For episodes
EPISODES (comma list, of seed 0, as legmanip eval draws them) of TASK (default multi-push-random), proxy unless
FIDELITY=full, behind the reachability filter with the policy's acts_with (standoff 2.3 cm), prints per step: the
chosen contact relative to the object's centroid (base frame, cm), the leg, the commanded motion (cm), the object's
planar move and turn, the mean flow before and after (cm), the goal flow at the chosen point (cm), and the closest
approach of the foot to its target (cm).

    EPISODES=15,36,38 python results/2026-12-21-s23/closer/stall_trace.py
"""
import json
import os

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (
    acting_stack,
    bundled_acting_settings,
    bundled_checkpoint,
    make_policy,
    object_label,
    reset_seed,
)
from legmanip.geometry import yaw_of
from legmanip.tasks import episodes

TASK = os.environ.get("TASK", "multi-push-random")
wanted = [int(i) for i in os.environ["EPISODES"].split(",")]
executor, tip_shield = bundled_acting_settings(bundled_checkpoint(TASK, "ours"))
env = LegManipEnv(EnvConfig(task=TASK, fidelity=os.environ.get("FIDELITY", "proxy"), legs=("FL", "FR"),
                            task_overrides=(("object_split", "test"),) if "multi" in TASK else (),
                            executor_overrides=executor))
policy = acting_stack(make_policy("ours", TASK, None, 0, env.executor_config.motion_scale_m), "ours", env,
                      tip_shield=tip_shield, reach_filter=True).policy
scale_m = env.executor_config.motion_scale_m
drawn = episodes(env.task, max(wanted) + 1, 0, object_names=env._object_names())
for i in wanted:
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": drawn[i]})
    done, rows = info["is_success"], []
    while not done:
        observation = pcpolicy.Observation.from_dict(obs)
        action = policy.act(observation)
        before, flow_before = env.scene.object_pose(), info["mean_flow_m"]
        point = observation.object_points[action.point_index]
        centroid = observation.object_points.mean(axis=0)
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        after = env.scene.object_pose()
        rows.append({"leg": action.leg,
                     "contact_rel_cm": np.round(100 * (point - centroid), 1).tolist(),
                     "motion_cm": np.round(100 * scale_m * np.asarray(action.motion), 1).tolist(),
                     "goal_flow_at_point_cm": np.round(100 * observation.goal_flow[action.point_index], 1).tolist(),
                     "moved_cm": round(100 * float(np.linalg.norm(after[:2, 3] - before[:2, 3])), 1),
                     "turn_deg": round(float(np.degrees(yaw_of(after) - yaw_of(before))), 1),
                     "flow_cm": [round(100 * flow_before, 1), round(100 * info["mean_flow_m"], 1)],
                     "unreachable": info["unreachable"],
                     "contact_error_cm": None if info["primitive"]["contact_error_m"] is None
                     else round(100 * info["primitive"]["contact_error_m"], 1)})
        done = term or trunc
    print(json.dumps({"episode": i, "object": object_label(drawn[i].obj), "success": bool(info["is_success"]),
                      "steps": rows}),
          flush=True)
