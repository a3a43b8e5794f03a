"""Probe: the paper's "if the object is out of reach, the controller moves the robot closer" in the short tasks, at
full fidelity. After a step whose contact the controller reports unreachable, the robot walks (legctl's Walking state,
as `legmanip long-push` does: legmanip.long_horizon.LongPushRunner._walk) to the pose that puts the object at the
task's nominal place ahead of the FL foot, heading kept; the unreachable step still counts, the walk does not.
MODE=none: plain eval. Bundled policy of TASK (default multi-push-random) with its acts_with, behind the reachability
filter, episodes 0..N-1 of seed 0, held-out objects (as legmanip eval runs them).

    MODE=walk python results/2026-12-21-s23/closer/walk_after_unreachable.py 40
"""
import json
import os
import sys
import types

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import acting_stack, bundled_acting_settings, bundled_checkpoint, make_policy, reset_seed
from legmanip.geometry import yaw_of
from legmanip.long_horizon import LongPushRunner
from legmanip.tasks import episodes

MODE = os.environ.get("MODE", "walk")
TASK = os.environ.get("TASK", "multi-push-random")
n = int(sys.argv[1])
executor, tip_shield = bundled_acting_settings(bundled_checkpoint(TASK, "ours"))
env = LegManipEnv(EnvConfig(task=TASK, fidelity="full", legs=("FL", "FR"),
                            task_overrides=(("object_split", "test"),) if "multi" in TASK else (),
                            executor_overrides=executor))
stack = acting_stack(make_policy("ours", TASK, None, 0, env.executor_config.motion_scale_m), "ours", env,
                     tip_shield=tip_shield, reach_filter=True)
walker = types.SimpleNamespace(config=types.SimpleNamespace(walk_settle_s=0.3))


def walk_closer(env) -> dict:
    scene = env.scene
    base, pose = scene.base_pose(), scene.object_pose()
    yaw = yaw_of(base[:3, :3])
    rotation = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    target_xy = pose[:2, 3] - rotation @ np.array(env.task.object_xy)
    walk = LongPushRunner._walk(walker, scene, scene.executor_state["controller"], (*target_xy, yaw))
    env._observation = env._observe()
    return walk


successes, walks, rows = 0, [], []
drawn = episodes(env.task, n, 0, object_names=env._object_names())
for i, episode in enumerate(drawn):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    done, steps, unreachable, flows, fell = info["is_success"], 0, 0, [], False
    while not done:
        action = stack.policy.act(pcpolicy.Observation.from_dict(obs))
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        steps += 1
        unreachable += int(info["unreachable"])
        flows.append(round(100 * info["mean_flow_m"], 1))
        fell |= info["fell"]
        done = term or trunc
        if not done and MODE == "walk" and info["unreachable"]:
            walk = walk_closer(env)
            walks.append(walk)
            flows.append("walk")
            if walk["fell"]:
                fell = True
                break
            obs = env._observation.to_dict()
    success = bool(info["is_success"]) and not fell
    successes += success
    print(json.dumps({"episode": i, "object": episode.obj.name if episode.obj.kind == "mesh" else "box",
                      "success": success, "flow_cm": flows, "unreachable": unreachable, "fell": fell}), flush=True)
print(json.dumps({"summary": {"success": successes, "episodes": n, "walks": len(walks),
                              "walk_falls": sum(w["fell"] for w in walks),
                              "median_walk_error_m": (float(np.median([w["position_error_m"] for w in walks]))
                                                      if walks else None)},
                  "mode": MODE, "task": TASK, "filter": stack.policy.stats()}))
