"""Probe: how far one level push moves a box, against the commanded length, at the flip task's ground friction
(1.0) and at the push tasks' (0.5), with the manipulating foot's stiffness KP (N/m, default the paper's 450;
ExecutorConfig.manipulation_kp_n_per_m). Session 23's push_gain.py plus KP and FRICTIONS. box-push-fixed's first box (env.reset(seed=0)), FL at the back face's centre,
motion (L, 0, 0), contact standoff 2.3 cm (the bundled policies' setting), FIDELITY (default proxy). One line per
(friction, commanded length): the box's forward move (cm).

    FIDELITY=full KP=900 FRICTIONS=1.0 python results/2026-12-24-s32/push-gain/push_gain.py
"""
import json
import os

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv

fidelity = os.environ.get("FIDELITY", "proxy")
kp = float(os.environ.get("KP", "450"))
for friction in [float(f) for f in os.environ.get("FRICTIONS", "0.5,1.0").split(",")]:
    for length_cm in (1.0, 2.0, 3.0, 5.0, 8.0):
        env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity=fidelity,
                                    task_overrides=(("object_friction", friction),),
                                    executor_overrides=(("contact_standoff_m", 0.023),
                                                        ("manipulation_kp_n_per_m", kp))))
        obs, _ = env.reset(seed=0)
        points = pcpolicy.Observation.from_dict(obs).object_points
        # the back face's centre: among the points nearest the robot, the one closest to the cloud's middle in y, z
        back = points[:, 0] < points[:, 0].min() + 0.005
        middle = np.abs(points[:, 1] - np.median(points[:, 1])) + np.abs(points[:, 2] - np.median(points[:, 2]))
        index = int(np.flatnonzero(back)[np.argmin(middle[back])])
        action = pcpolicy.Action(leg="FL", point_index=index,
                                 motion=np.array([length_cm / 100 / env.executor_config.motion_scale_m, 0.0, 0.0]))
        start_pose = env.scene.object_pose()
        start = start_pose[:3, 3].copy()
        _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL",)))
        end_pose = env.scene.object_pose()
        moved = end_pose[:3, 3] - start
        # tilt: the angle between the box's up axis (in the world) before and after the push
        turn = end_pose[:3, :3] @ start_pose[:3, :3].T
        tilt_deg = float(np.degrees(np.arccos(np.clip(turn[2, 2], -1.0, 1.0))))
        print(json.dumps({"fidelity": fidelity, "kp": kp, "friction": friction, "commanded_cm": length_cm,
                          "moved_x_cm": round(100 * float(moved[0]), 2), "moved_y_cm": round(100 * float(moved[1]), 2),
                          "tilt_deg": round(tilt_deg, 1),
                          "contact_height_cm": round(100 * float(points[index, 2] - points[:, 2].min()), 1),
                          "unreachable": info["unreachable"]}), flush=True)
        env.close()
