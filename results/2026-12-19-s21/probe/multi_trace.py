"""Probe: how the bundled multi-object policy loses its episodes: after every step the mean flow (cm), whether the
contact was unreachable and why, the object's distance ahead of the FL/FR shoulders (cm) and its residual tilt (deg).
MuJoCo, seed 0 episodes as `legmanip eval` draws them, the policy's acts_with (contact standoff) and reach filter.

    FIDELITY=full TASK=multi-push-fixed [FLOOR=0.023] python results/2026-12-19-s21/probe/multi_trace.py 2 3 8 ...
"""
import json
import os
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (bundled_acting_settings, bundled_checkpoint, make_policy, reset_seed,
                               with_reach_filter)
from legmanip.flow import residual_tilt_deg
from legmanip.geometry import quat_to_matrix
from legmanip.tasks import episodes

task, fidelity = os.environ.get("TASK", "multi-push-fixed"), os.environ.get("FIDELITY", "full")
checkpoint = os.environ.get("CKPT") or bundled_checkpoint(task, "ours")
executor, _ = bundled_acting_settings(bundled_checkpoint(task, "ours"))
# FLOOR (m): also keep the foot centre this far above the floor (ExecutorConfig.min_foot_height_m)
executor += ((("min_foot_height_m", float(os.environ["FLOOR"])),) if os.environ.get("FLOOR") else ())
env = LegManipEnv(EnvConfig(task=task, fidelity=fidelity, legs=("FL", "FR"), task_overrides=(("object_split", "test"),),
                            executor_overrides=executor))
policy = with_reach_filter(make_policy("ours", task, checkpoint, 0, env.executor_config.motion_scale_m), "ours",
                           env, True)
wanted = [int(a) for a in sys.argv[1:]]
drawn = episodes(env.task, max(wanted) + 1, 0, object_names=env._object_names())
for index in wanted:
    obs, info = env.reset(seed=reset_seed(0, index), options={"episode": drawn[index]})
    rows, done = [], info["is_success"]
    while not done:
        action = policy.act(pcpolicy.Observation.from_dict(obs))
        contact = obs["object_points"][action.point_index]
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        state = env.scene.sim.state()
        ahead = quat_to_matrix(state.base_quat).T @ (env.scene.object_pose()[:3, 3] - state.base_pos)
        p = info["primitive"]
        rows.append({"leg": action.leg, "contact_cm": np.round(100 * contact, 1).tolist(),
                     "motion_cm": np.round(100 * np.asarray(action.motion), 1).tolist(),
                     "flow_cm": round(100 * info["mean_flow_m"], 1), "unreach": p["reason"] if p["unreachable"] else "",
                     "obj_base_cm": np.round(100 * ahead, 1).tolist(),
                     "tilt": round(residual_tilt_deg(obs["object_points"], obs["goal_flow"]), 0)})
        done = term or trunc or info["fell"]
    print(json.dumps({"episode": index, "object": drawn[index].obj.name,
                      "success": bool(info["is_success"]), "steps": rows}), flush=True)
