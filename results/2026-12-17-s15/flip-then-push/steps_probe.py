"""Probe (session 15, not shipped): flip-then-push, with each step's leg, contact point and motion (base frame), whether
it was unreachable, the mean flow after it and the object cloud's mean; episodes 2..EPISODES-1 only.

    python results/2026-12-17-s15/flip-then-push/probe.py FLIP_METHOD FLIP_CHECKPOINT|- EPISODES [TILT_DEG] [PUSH_CHECKPOINT]

Session 14's probe, with the push policy's checkpoint as an argument (default: the bundled box-push-random policy),
so that a box policy fine-tuned on standing boxes at the flip task's friction can take the push phase.

box-flip-push, MuJoCo, proxy, episodes 0..EPISODES-1 of seed 0, as `legmanip eval` runs them (reachability filter).
Each step, the residual rotation from the object cloud to its goal (Kabsch fit of the points to points + goal
flow) decides who acts: while its tilt (angle between the rotated and the true vertical) exceeds TILT_DEG (30),
the flip method, with the task's executor (legctl's 3.5 cm approach clearance); after, the bundled box-push-random
policy, which was trained to push a box to a goal on its face, with the executor of the push tasks (straight
approach: the box policy falls from 85 % to 7.5 % with the clearance, session 11).
"""
import dataclasses
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv, make_executor
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.methods import method_legs
from legmanip.tasks import episodes


def residual_tilt_deg(observation):
    """Tilt (deg) of the rotation that best maps the object points onto points + goal flow."""
    p = observation.object_points.astype(np.float64)
    q = p + observation.goal_flow
    p0, q0 = p - p.mean(0), q - q.mean(0)
    u, _, vt = np.linalg.svd(p0.T @ q0)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rot = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return float(np.degrees(np.arccos(np.clip(rot[2, 2], -1.0, 1.0))))


flip_method, flip_checkpoint, n = sys.argv[1], (None if sys.argv[2] == "-" else sys.argv[2]), int(sys.argv[3])
tilt_limit = float(sys.argv[4]) if len(sys.argv) > 4 else 30.0
push_checkpoint = sys.argv[5] if len(sys.argv) > 5 else None
env = LegManipEnv(EnvConfig(task="box-flip-push", sim="mujoco", fidelity="proxy", legs=method_legs("ours")))
scale = env.executor_config.motion_scale_m
flip = with_reach_filter(make_policy(flip_method, "box-flip-push", flip_checkpoint, 0, scale), flip_method, env, enabled=True)
push = with_reach_filter(make_policy("ours", "box-push-random", push_checkpoint, 0, scale), "ours", env, enabled=True)
flip_executor = env.executor
push_executor = make_executor("proxy", dataclasses.replace(env.executor_config, approach_clearance_m=0.0))
wins = 0
for i, episode in list(enumerate(episodes(env.task, n, 0)))[2:n]:
    env.executor = flip_executor
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    done, who = info["is_success"], []
    while not done:
        observation = pcpolicy.Observation.from_dict(obs)
        tilt = residual_tilt_deg(observation)
        policy = flip if tilt > tilt_limit else push
        env.executor = flip_executor if policy is flip else push_executor
        act = policy.act(observation)
        obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(act, env.config.legs))
        p = observation.object_points[act.point_index]
        who.append(("flip" if policy is flip else "push", round(tilt), act.leg, [round(float(v), 3) for v in p],
                    [round(float(v), 2) for v in act.motion], bool(info["unreachable"]), round(float(info["mean_flow_m"]), 3),
                    [round(float(v), 3) for v in observation.object_points.mean(0)]))
        done = terminated or truncated
    wins += bool(info["is_success"])
    print(json.dumps({"episode": i, "success": bool(info["is_success"]), "final_flow_m": round(info["mean_flow_m"], 4),
                      "steps": who}), flush=True)
print(json.dumps({"flip_method": flip_method, "flip_checkpoint": flip_checkpoint, "episodes": n,
                  "tilt_limit_deg": tilt_limit, "push_checkpoint": push_checkpoint, "successes": wins}))
env.close()
