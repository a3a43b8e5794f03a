"""Probe: where the scripted lifted flip + low push loses reach at full fidelity (MuJoCo, seed 0 episodes).
Logs, before each step, the robot base's drift from its episode start (world xy, yaw), the object's centre in the
base frame, the planner's contact (base frame) and the step's outcome and reason.

    FIDELITY=full CROUCH=0.05 python results/2026-12-17-s17/reach/reach_diag.py EPISODE [EPISODE ...]

CROUCH (m, default 0): the executor's reach_crouch_m (legctl 0.1.7).
"""
import json
import os
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.geometry import invert
from legmanip.tasks import episodes

wanted = [int(a) for a in sys.argv[1:]]
fidelity = os.environ.get("FIDELITY", "full")
crouch = float(os.environ.get("CROUCH", "0"))
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity=fidelity, legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", crouch),)))
policy = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=env.executor_config.motion_scale_m,
                                 flip_lift=0.55, contact_height=0.03, push_down=0.0)
all_eps = list(episodes(env.task, max(wanted) + 1, 0))
for i in wanted:
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": all_eps[i]})
    scene = env.scene
    start = scene.base_pose().copy()
    done, k = info["is_success"], 0
    while not done:
        base = scene.base_pose()
        drift = invert(start) @ base
        obj_b = (invert(base) @ scene.object_pose())[:3, 3]
        action = policy.act(pcpolicy.Observation.from_dict(obs))
        contact_b = np.asarray(obs["object_points"][action.point_index], dtype=float)
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        print(json.dumps({
            "episode": i, "step": k, "leg": action.leg,
            "drift_xy_cm": np.round(100 * drift[:2, 3], 1).tolist(),
            "drift_yaw_deg": round(float(np.degrees(np.arctan2(drift[1, 0], drift[0, 0]))), 1),
            "base_z": round(float(base[2, 3]), 3),
            "object_base_cm": np.round(100 * obj_b, 1).tolist(),
            "contact_base_cm": np.round(100 * contact_b, 1).tolist(),
            "motion": np.round(np.asarray(action.motion, dtype=float), 2).tolist(),
            "flow_cm": round(100 * info["mean_flow_m"], 1), "unreachable": bool(info["unreachable"]),
            "reason": info.get("primitive", {}).get("reason", ""), "fell": bool(info["fell"]),
            "crouch_cm": round(100 * env.scene.executor_state["controller"].crouch, 1) if fidelity == "full" else None,
        }), flush=True)
        k += 1
        done = term or trunc
