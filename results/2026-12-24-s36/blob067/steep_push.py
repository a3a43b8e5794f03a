"""Probe: is there a push that slides blob067 (the held-out object no policy has ever won) without tipping it?
From the start of each of its episodes, one scripted push (pcpolicy.PlanningPolicy): contact HEIGHT m above the
cloud's lowest point on the side away from the goal, nearest the centre line; motion along the goal direction
with downward part DOWN (in units of the motion scale, 12 cm; so DOWN 0.6 at full length is a 31 deg slope).
The bundled multi policy's executor settings (contact standoff), full fidelity, MuJoCo. After the step: how far
the object slid (cm), how far toward the goal (cm), its tilt (deg) and the mean flow (cm).

    SEED=0 TASK=multi-push-fixed OBJECT=blob067 python steep_push.py HEIGHTS DOWNS EPISODES
    e.g. python steep_push.py 0.02,0.035,0.05 0,0.3,0.6,1.0 40
"""
import json
import os
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import bundled_acting_settings, bundled_checkpoint_of_run, reset_to_episode
from legmanip.tasks import episodes

heights = [float(h) for h in sys.argv[1].split(",")]
downs = [float(d) for d in sys.argv[2].split(",")]
n = int(sys.argv[3])
seed, task, only = int(os.environ.get("SEED", "0")), os.environ.get("TASK", "multi-push-fixed"), os.environ.get(
    "OBJECT", "blob067")
fidelity = os.environ.get("FIDELITY", "full")
executor, _ = bundled_acting_settings(bundled_checkpoint_of_run(task, "ours", None))
env = LegManipEnv(EnvConfig(task=task, fidelity=fidelity, legs=("FL", "FR"), task_overrides=(("object_split", "test"),),
                            executor_overrides=executor))
drawn = episodes(env.task, n, seed, object_names=env._object_names())
indices = [i for i, e in enumerate(drawn) if e.obj.name == only]
for height in heights:
    for down in downs:
        planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=env.executor_config.motion_scale_m,
                                          contact_height=height, push_down=down)
        rows = []
        for i in indices:
            obs, info, _ = reset_to_episode(env, seed, i, drawn)
            before = env.scene.object_pose()
            goal_dir = np.asarray(obs["goal_flow"], dtype=float).mean(axis=0)[:2]
            action = planner.act(pcpolicy.Observation.from_dict(obs))
            contact = np.asarray(obs["object_points"])[action.point_index]
            _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
            after = env.scene.object_pose()
            tilt = float(np.degrees(np.arccos(np.clip((before[:3, :3] @ after[:3, :3].T)[2, 2], -1, 1))))
            slide = (after[:3, 3] - before[:3, 3])[:2]
            rows.append({"episode": i, "contact_z_cm": round(100 * float(contact[2]), 1),
                         "slid_cm": round(100 * float(np.linalg.norm(slide)), 1),
                         "toward_goal_cm": round(100 * float(slide @ goal_dir / np.linalg.norm(goal_dir)), 1),
                         "tilt_deg": round(tilt, 0), "flow_cm": round(100 * info["mean_flow_m"], 1),
                         "unreachable": bool(info["unreachable"]), "fell": bool(info["fell"])})
        print(json.dumps({"object": only, "task": task, "seed": seed, "height_m": height, "down": down,
                          "tipped_over_20deg": sum(r["tilt_deg"] > 20 for r in rows), "rows": rows}), flush=True)
env.close()
