"""Session 31's step trace plus how each push moved the object as a rigid body: its horizontal translation, the
part of it toward the goal position, and how far it turned about the vertical (yaw) and off it (tilt). Tells a
push that slides the object from one that spins or rolls it in place (points move, the flow does not fall).

Acts as eval acts (bundled policy, its acts_with, behind the reachability filter; full fidelity, MuJoCo).
  python results/2026-12-24-s32/trace/step_trace_pose.py TASK EPISODES SEED > OUT.jsonl
"""

import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (acting_stack, bundled_acting_settings, bundled_checkpoint, make_policy, object_label,
                               reset_to_episode)
from legmanip.flow import mean_flow
from legmanip.tasks import episodes as episodes_of

task, episodes, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
checkpoint = bundled_checkpoint(task, "ours")
executor_settings, tip_shield = bundled_acting_settings(checkpoint)
overrides = (("object_split", "test"),) if task.startswith("multi") else ()
env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), task_overrides=overrides,
                            executor_overrides=executor_settings))
policy = make_policy("ours", task, checkpoint, seed, env.executor_config.motion_scale_m)
actor = acting_stack(policy, "ours", env, tip_shield=tip_shield, reach_filter=True).policy
drawn = episodes_of(env.task, episodes, seed, object_names=env._object_names())
for i in range(episodes):
    obs, info, episode = reset_to_episode(env, seed, i, drawn)
    done, step = info["is_success"] or info["fell"], 0
    while not done:
        scene = env.scene
        before = scene.sim.object_pose(scene.object_name)
        goal_xy = scene.goal_pose[:2, 3]
        flow_before = info["mean_flow_m"]
        action = actor.act(pcpolicy.Observation.from_dict(obs))
        obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        after = scene.sim.object_pose(scene.object_name)
        moved = mean_flow(scene.model_points, before, after)  # how far the object's points moved, on average
        push = action.motion * env.executor_config.motion_scale_m
        step_xy = after[:2, 3] - before[:2, 3]
        turn = after[:3, :3] @ before[:3, :3].T
        yaw_deg = float(np.degrees(np.arctan2(turn[1, 0], turn[0, 0])))
        tilt_deg = float(np.degrees(np.arccos(np.clip(turn[2, 2], -1.0, 1.0))))
        to_goal = goal_xy - before[:2, 3]
        toward_cm = 100 * float(step_xy @ to_goal / max(np.linalg.norm(to_goal), 1e-9))
        print(json.dumps({"episode": i, "object": object_label(episode.obj), "step": step, "leg": action.leg,
                          "flow_before_cm": round(100 * flow_before, 2),
                          "flow_after_cm": round(100 * info["mean_flow_m"], 2),
                          "push_cm": np.round(100 * push, 2).tolist(),
                          "push_len_cm": round(float(100 * np.linalg.norm(push)), 2),
                          "moved_cm": round(100 * moved, 2), "slid_cm": round(float(100 * np.linalg.norm(step_xy)), 2),
                          "toward_goal_cm": round(toward_cm, 2), "goal_dist_cm": round(100 * float(np.linalg.norm(to_goal)), 2),
                          "yaw_deg": round(yaw_deg, 1), "tilt_deg": round(tilt_deg, 1),
                          "unreachable": info["unreachable"],
                          "success": bool(info["is_success"])}), flush=True)
        step += 1
        done = terminated or truncated
env.close()
