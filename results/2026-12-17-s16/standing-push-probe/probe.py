"""Probe: one straight push on the back face of a standing box (the post-flip shape) at friction F.

For each of N episodes of box-push-random with box_width 4-8 cm and box_height 5-10 cm (standing boxes), one
push from each start state: contact at the back face's middle at height H above the ground, motion
(X, 0, Z) * motion_scale. Prints the box's travel, tilt and the flow left.
usage: probe.py FRICTION N  (heights and motions below)
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.tasks import episodes

sys.path.insert(0, "tools")
from push_motion import tilt_and_turn_deg

friction, n = float(sys.argv[1]), int(sys.argv[2])
overrides = (("box_width", (0.04, 0.08)), ("box_height", (0.05, 0.10)), ("object_friction", friction))
env = LegManipEnv(EnvConfig(task="box-push-random", sim="mujoco", fidelity="proxy", legs=("FL", "FR"),
                            task_overrides=overrides))
scale = env.executor_config.motion_scale_m
motions = [(1.0, 0.0, 0.0), (1.0, 0.0, -0.2), (1.0, 0.0, -0.4), (0.8, 0.0, -0.6)]
for i, ep in enumerate(episodes(env.task, n, 0)):
    for h in (0.025, 0.035, 0.05):
        for m in motions:
            obs, info = env.reset(seed=reset_seed(0, i), options={"episode": ep})
            flow0 = float(np.linalg.norm(obs["goal_flow"], axis=1).mean())
            pts = np.asarray(obs["object_points"])
            ground = pts[:, 2].min()
            centre_y = np.median(pts[:, 1])
            band = pts[np.abs(pts[:, 2] - (ground + h)) < 0.006]
            if len(band) == 0:
                continue
            cand = band[np.argsort(band[:, 0])[: max(3, len(band) // 10)]]
            target = cand[np.argmin(np.abs(cand[:, 1] - centre_y))]
            index = int(np.argmin(np.linalg.norm(pts - target, axis=1)))
            leg = "FL" if pts[index, 1] >= 0.0 else "FR"
            action = pcpolicy.Action(leg=leg, point_index=index, motion=np.array(m))
            obs, r, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
            tilt, turn = tilt_and_turn_deg(env.scene.start_pose, env.scene.object_pose())
            travel = np.linalg.norm(env.scene.object_pose()[:2, 3] - env.scene.start_pose[:2, 3])
            flow1 = float(np.linalg.norm(obs["goal_flow"], axis=1).mean())
            print(json.dumps(dict(episode=i, box_cm=[round(100 * s, 1) for s in ep.obj.size],
                                  height_cm=round(100 * float(pts[index, 2] - ground), 1), motion=m, leg=leg,
                                  unreachable=info["unreachable"], tilt=round(tilt, 1), turn=round(turn, 1),
                                  travel_cm=round(100 * travel, 1), flow_before_cm=round(100 * flow0, 1),
                                  flow_after_cm=round(100 * flow1, 1))), flush=True)
