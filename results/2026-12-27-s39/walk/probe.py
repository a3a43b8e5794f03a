"""Probe: walking closer when the chosen contact is out of reach, in the short tasks (paper: "If the object is out
of reach, the controller moves the robot closer"). `legmanip eval` as it is, with run_episodes replaced:

MODE=after : after a step whose contact the controller reported unreachable, walk (the step counts, the walk not);
MODE=before: before a step whose chosen contact fails the controller's reach test, walk and choose again (at most
             MAX_WALKS walks an episode; the walk is not a step).
The walk (legctl's Walking state, as legmanip long-push runs it) goes to the pose that puts the object (simulator
pose: a probe) at the task's nominal place ahead of the nearer front foot, heading kept. (Run with legmanip
0.1.38's LongPushRunner._walk, which legmanip 0.1.39 moved to legmanip.executor.walk_to unchanged.)

    MODE=before python results/2026-12-27-s39/walk/probe.py --task box-flip-push --seed 0 --out F.json
"""
import os
import sys
import time

import numpy as np

import pcpolicy
from legmanip import evaluate
from legmanip.geometry import invert, yaw_of
from legmanip.executor import walk_to

MODE = os.environ.get("MODE", "before")
MAX_WALKS = int(os.environ.get("MAX_WALKS", "3"))
WALKS = []


def walk_closer(env) -> dict:
    scene = env.scene
    base, pose = scene.base_pose(), scene.object_pose()
    local = (invert(base) @ pose)[:3, 3]
    nominal = np.array(env.task.object_xy)
    nominal[1] = np.copysign(abs(nominal[1]), local[1]) if len(env.config.legs) > 1 else nominal[1]
    yaw = yaw_of(base[:3, :3])
    rotation = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    target_xy = pose[:2, 3] - rotation @ nominal
    walk = walk_to(scene, (*target_xy, yaw), 0.3)
    walk["object_base_before"] = np.round(local[:2], 4).tolist()
    WALKS.append(walk)
    env._observation = env._observe()
    return walk


def run_episodes(env, policy, n, seed, progress=False):
    drawn = evaluate.episodes(env.task, n, seed, object_names=env._object_names())
    outcomes = []
    for i in range(n):
        started = time.perf_counter()
        obs, info, episode = evaluate.reset_to_episode(env, seed, i, drawn)
        steps, falls, unreachable, walks = info["steps"], 0, 0, 0
        done = info["is_success"] or info["fell"]
        while not done:
            action = policy.act(pcpolicy.Observation.from_dict(obs))
            if MODE == "before" and walks < MAX_WALKS and not env.reachable_actions(
                    action.leg, np.array([action.point_index]), np.asarray(action.motion)[None])[0]:
                walks += 1
                if walk_closer(env)["fell"]:
                    falls += 1
                    break
                obs = env.observation.to_dict()
                continue
            obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
            steps += 1
            falls += int(info["fell"])
            unreachable += int(info["unreachable"])
            done = terminated or truncated
            if not done and MODE == "after" and info["unreachable"] and walks < MAX_WALKS:
                walks += 1
                if walk_closer(env)["fell"]:
                    falls += 1
                    break
                obs = env.observation.to_dict()
        success = bool(info["is_success"]) and falls == 0
        outcomes.append(evaluate.EpisodeOutcome(index=i, object_name=evaluate.object_label(episode.obj),
                                                success=success, final_flow_m=env.mean_flow(), steps=steps,
                                                falls=falls, unreachable=unreachable,
                                                wall_s=time.perf_counter() - started))
        print(f"episode {i}: success={success} flow={env.mean_flow():.3f} steps={steps} walks={walks} "
              f"unreachable={unreachable}", file=sys.stderr, flush=True)
    print(f"walks {len(WALKS)} falls {sum(w['fell'] for w in WALKS)} median error "
          f"{np.median([w['position_error_m'] for w in WALKS]) if WALKS else None}", file=sys.stderr, flush=True)
    return outcomes


evaluate.run_episodes = run_episodes
sys.exit(evaluate.main(sys.argv[1:]))
