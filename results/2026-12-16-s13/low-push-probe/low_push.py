"""Probe: one straight +x push (8 cm) on the back of a held-out object at several contact heights; tilt after."""
import json, sys
import numpy as np
import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.tasks import episodes
sys.path.insert(0, "tools")
from push_motion import tilt_and_turn_deg

names = sys.argv[1].split(",")
env = LegManipEnv(EnvConfig(task="multi-push-fixed", sim="mujoco", fidelity="proxy", legs=("FL", "FR"),
                            task_overrides=(("object_split", "test"),)))
scale = env.executor_config.motion_scale_m
eps = [(i, e) for i, e in enumerate(episodes(env.task, 40, 0, object_names=env._object_names())) if e.obj.name in names]
for i, ep in eps[:6]:
    for h in (0.010, 0.02, 0.03, 0.045):
        obs, info = env.reset(seed=reset_seed(0, i), options={"episode": ep})
        pts = np.asarray(obs["object_points"])
        ground = pts[:, 2].min()
        centre_y = np.median(pts[:, 1])
        # back face: the points with the smallest x near the wanted height and the object's middle
        band = pts[np.abs(pts[:, 2] - (ground + h)) < 0.006]
        if len(band) == 0:
            continue
        cand = band[np.argsort(band[:, 0])[: max(3, len(band) // 10)]]
        target = cand[np.argmin(np.abs(cand[:, 1] - centre_y))]
        index = int(np.argmin(np.linalg.norm(pts - target, axis=1)))
        leg = "FL" if pts[index, 1] >= 0.0 else "FR"
        action = pcpolicy.Action(leg=leg, point_index=index, motion=np.array([0.08 / scale, 0.0, 0.0]))
        obs, r, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        tilt, turn = tilt_and_turn_deg(env.scene.start_pose, env.scene.object_pose())
        travel = np.linalg.norm(env.scene.object_pose()[:2, 3] - env.scene.start_pose[:2, 3])
        print(json.dumps(dict(object=ep.obj.name, episode=i, height_cm=round(100 * float(pts[index, 2] - ground), 1), leg=leg,
                              unreachable=info["unreachable"], tilt=round(tilt, 1), turn=round(turn, 1), travel_cm=round(100 * travel, 1))), flush=True)
