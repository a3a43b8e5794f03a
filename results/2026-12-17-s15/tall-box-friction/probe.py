"""Probe (session 14): box-push-random on boxes standing on their side, the geometry a flip leaves.

    python results/2026-12-17-s15/tall-box-friction/probe.py METHOD EPISODES [OBJECT_FRICTION] [CHECKPOINT]

Session 15: as session 14's tall-box probe, with the object friction as an argument (0.5 as the push tasks;
box-flip-push uses 1.0, which session 14's probe left out), and the policy's checkpoint (default: the bundled one).

A box flipped by 90 deg about x stands W = 5-10 cm high on an L x H base (H = 4-8 cm across): box-push-random with
box_width (0.04, 0.08) and box_height (0.05, 0.10). MuJoCo, proxy, episodes 0..EPISODES-1 of seed 0, the method's
bundled box-push-random policy (or the planner) behind the reachability filter, the push tasks' straight approach.
Prints one JSON line per episode (success, final flow, final tilt of the box in deg) and a summary.
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.methods import method_legs
from legmanip.tasks import episodes

method, n = sys.argv[1], int(sys.argv[2])
friction = float(sys.argv[3]) if len(sys.argv) > 3 else 0.5
checkpoint = sys.argv[4] if len(sys.argv) > 4 else None
tall = (("box_width", (0.04, 0.08)), ("box_height", (0.05, 0.10)), ("object_friction", friction))
env = LegManipEnv(EnvConfig(task="box-push-random", sim="mujoco", fidelity="proxy", legs=method_legs(method),
                            task_overrides=tall))
policy = with_reach_filter(make_policy(method, "box-push-random", checkpoint, 0, env.executor_config.motion_scale_m),
                           method, env, enabled=True)
wins, tipped = 0, 0
for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    start = env.scene.start_pose
    done = info["is_success"]
    while not done:
        action = policy.act(pcpolicy.Observation.from_dict(obs))
        obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        done = terminated or truncated
    pose = env.scene.object_pose()
    tilt = float(np.degrees(np.arccos(np.clip(start[:3, 2] @ pose[:3, 2], -1.0, 1.0))))
    wins += bool(info["is_success"])
    tipped += tilt > 20.0
    print(json.dumps({"episode": i, "success": bool(info["is_success"]),
                      "final_flow_m": round(info["mean_flow_m"], 4), "final_tilt_deg": round(tilt, 1)}), flush=True)
print(json.dumps({"method": method, "checkpoint": checkpoint, "object_friction": friction, "episodes": n,
                  "successes": wins, "ended_tipped": tipped}))
env.close()
