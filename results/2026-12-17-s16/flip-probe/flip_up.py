"""Probe: the planner's flip contact with an upward motion component, on box-flip-push episodes (proxy, MuJoCo,
seed 0, the task's executor with its 3.5 cm approach clearance). One flip step each; prints whether the goal face
came up (residual tilt <= 30 deg) and how far the box moved.

    python results/2026-12-17-s16/flip-probe/flip_up.py EPISODES(comma list) Z[,Z...] [DROP_M]

DROP_M moves the contact down the side by that much (the point nearest the planner's contact minus DROP_M in z on
the same side).
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.flow import residual_tilt_deg
from legmanip.tasks import episodes

wanted = [int(a) for a in sys.argv[1].split(",")]
zs = [float(a) for a in sys.argv[2].split(",")]
drop = float(sys.argv[3]) if len(sys.argv) > 3 else 0.0
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR")))
planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=env.executor_config.motion_scale_m)
drawn = episodes(env.task, max(wanted) + 1, 0)
for i in wanted:
    for z in zs:
        obs, info = env.reset(seed=reset_seed(0, i), options={"episode": drawn[i]})
        o = pcpolicy.Observation.from_dict(obs)
        action = planner.act(o)
        pts = o.object_points
        index = action.point_index
        if drop > 0:
            target = pts[index] - np.array([0.0, 0.0, drop])
            index = int(np.argmin(np.linalg.norm(pts - target, axis=1)))
        horizontal = np.asarray(action.motion[:2]) / max(np.linalg.norm(action.motion[:2]), 1e-9)
        motion = np.array([*(horizontal * np.sqrt(max(0.0, 1 - z * z))), z])
        start = env.scene.object_pose().copy()
        obs, _, _, _, info = env.step(pcpolicy.spaces.encode_action(
            pcpolicy.Action(leg=action.leg, point_index=index, motion=motion), env.config.legs))
        tilt = residual_tilt_deg(obs["object_points"], obs["goal_flow"])
        moved = float(np.linalg.norm(env.scene.object_pose()[:2, 3] - start[:2, 3]))
        print(json.dumps({"episode": i, "box_cm": [round(100 * s, 1) for s in drawn[i].obj.size], "z": z, "drop_m": drop,
                          "up": tilt <= 30.0, "tilt_left": round(tilt, 1), "moved_cm": round(100 * moved, 1),
                          "unreachable": info["unreachable"]}), flush=True)
