"""Probe: can the foot slide each held-out object without tipping it? One scripted push per episode, as low and as
level as the foot allows: contact HEIGHT m above the cloud's lowest point at the back, centred on the line along the
goal direction (pcpolicy.PlanningPolicy(contact_height=HEIGHT, push_down=PUSH_DOWN, default 0)), with the foot centre stopped 2.3 cm
short of it (contact standoff). After the step: how far the object moved (cm) and how far it tilted (deg,
the angle its up axis turned). Proxy fidelity, MuJoCo, multi-push-fixed episodes 0..N-1 of seed SEED.

    HEIGHT=0.023 SEED=0 [PUSH_DOWN=0.2] [PUSH_GAIN=1] [OBJECTS=blob067,blob077] python results/2026-12-19-s21/probe/low_push.py 40
"""
import json
import os
import sys
from collections import defaultdict

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.tasks import episodes

height, seed, n = float(os.environ.get("HEIGHT", "0.023")), int(os.environ.get("SEED", "0")), int(sys.argv[1])
push_gain = float(os.environ.get("PUSH_GAIN", "1"))  # push length per metre to go (PlanningPolicy.push_gain)
push_down = float(os.environ.get("PUSH_DOWN", "0"))  # the motion's downward part (PlanningPolicy.push_down)
only = set(filter(None, os.environ.get("OBJECTS", "").split(",")))  # run only these objects' episodes
env = LegManipEnv(EnvConfig(task="multi-push-fixed", fidelity="proxy", legs=("FL", "FR"),
                            task_overrides=(("object_split", "test"),),
                            executor_overrides=(("contact_standoff_m", 0.023),)))
planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=env.executor_config.motion_scale_m,
                                  contact_height=height, push_down=push_down,
                                  push_gain=push_gain)
by = defaultdict(list)
for index, episode in enumerate(episodes(env.task, n, seed, object_names=env._object_names())):
    if only and episode.obj.name not in only:
        continue
    obs, _ = env.reset(seed=reset_seed(seed, index), options={"episode": episode})
    before = env.scene.object_pose()
    action = planner.act(pcpolicy.Observation.from_dict(obs))
    obs, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
    after = env.scene.object_pose()
    tilt = float(np.degrees(np.arccos(np.clip((before[:3, :3] @ after[:3, :3].T)[2, 2], -1, 1))))
    moved = float(np.linalg.norm((after[:3, 3] - before[:3, 3])[:2]))
    by[episode.obj.name].append((round(100 * moved, 1), round(tilt, 0), bool(info["unreachable"])))
for name, rows in sorted(by.items()):
    tipped = sum(t > 20 for _, t, _ in rows)
    print(json.dumps({"object": name, "height_m": height, "push_down": push_down, "push_gain": push_gain, "episodes": len(rows), "tipped_over_20deg": tipped,
                      "moved_cm_tilt_deg_unreachable": rows}))
