"""Probe (session 15, not shipped): push the box while it is flat, flip it last, so that no push meets it standing.

    python results/2026-12-17-s15/push-then-flip/probe.py EPISODES [TOLERANCE_M] [MAX_PUSHES] [MAX_FLIP_X_M]

box-flip-push, MuJoCo, proxy, episodes 0..EPISODES-1 of seed 0, the planning baseline's primitives. Session 14 found
that flips are accurate and the pushes after them lose the episode, and this session that the flip task's object
friction (1.0) is why: at it, planning pushes boxes of the flipped shape to their goals in 6 of 20 and the box
policy in 4 of 20 (17 and 16 of 20 at the push tasks' 0.5). A flat box is harder to tip. So, each step:

- The goal transform T is the rigid fit of the object points to points + goal flow (exact for noise-free flow).
  While it tilts the box by more than 45 deg, the flip is still to come. A pivot about the bottom edge on the side
  the top goes to (e, horizontal) moves the centre by (w + h) / 2 along e, with w the box's extent along e and h
  its height, both read off the cloud. So the box should be flipped from c* = T c - (w + h) / 2 e, c its centre
  (mid-extent of the cloud).
- If the centre is more than TOLERANCE_M (0.02) from c* and fewer than MAX_PUSHES (4) pushes were made, push toward
  c* (the planner's push, given the translation c* - c as its goal flow, straight approach); else flip (the
  planner's flip, with the task's 3.5 cm approach clearance). After the flip, the planner's pushes (straight).
- MAX_FLIP_X_M (default: none) caps c*'s x (base frame): the leg reaches a top edge less far forward than a foot on
  the ground, so the rest of the way forward is left to pushes after the flip (forward pushes tip a standing box
  less readily than lateral ones: its lever along x is L / 2 = 2.5-5 cm, across it H / 2 = 2-4 cm).

Prints one JSON line per episode and a summary.
"""
import dataclasses
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv, make_executor
from legmanip.evaluate import reset_seed
from legmanip.methods import method_legs
from legmanip.tasks import episodes


def goal_rotation_translation(points, flow):
    """Returns (R, t) of the rigid transform that best maps points onto points + flow (Kabsch)."""
    q = points + flow
    p0, q0 = points.mean(0), q.mean(0)
    u, _, vt = np.linalg.svd((points - p0).T @ (q - q0))
    d = np.sign(np.linalg.det(vt.T @ u.T))
    rotation = vt.T @ np.diag([1.0, 1.0, d]) @ u.T
    return rotation, q0 - rotation @ p0


n = int(sys.argv[1])
tolerance = float(sys.argv[2]) if len(sys.argv) > 2 else 0.02
max_pushes = int(sys.argv[3]) if len(sys.argv) > 3 else 4
max_flip_x = float(sys.argv[4]) if len(sys.argv) > 4 else np.inf
env = LegManipEnv(EnvConfig(task="box-flip-push", sim="mujoco", fidelity="proxy", legs=method_legs("planning")))
planner = pcpolicy.PlanningPolicy(method_legs("planning"), motion_scale=env.executor_config.motion_scale_m)
flip_executor = env.executor
push_executor = make_executor("proxy", dataclasses.replace(env.executor_config, approach_clearance_m=0.0))
wins = 0
for i, episode in enumerate(episodes(env.task, n, 0)):
    env.executor = flip_executor
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    done, steps, pushes = info["is_success"], [], 0
    while not done:
        observation = pcpolicy.Observation.from_dict(obs)
        points, flow = observation.object_points.astype(np.float64), observation.goal_flow.astype(np.float64)
        rotation, translation = goal_rotation_translation(points, flow)
        tilt = float(np.degrees(np.arccos(np.clip(rotation[2, 2], -1.0, 1.0))))
        kind = "push"
        if tilt > 45.0:
            centre = (points.min(0) + points.max(0)) / 2
            top = points[:, 2] >= points[:, 2].max() - 0.15 * np.ptp(points[:, 2])
            side = flow[top].mean(0) - flow.mean(0)
            side[2] = 0.0
            side /= max(np.linalg.norm(side), 1e-9)
            width = float(np.ptp(points @ side))
            height = float(np.ptp(points[:, 2]))
            target = rotation @ centre + translation - 0.5 * (width + height) * side
            target[0] = min(target[0], max_flip_x)
            offset = target - centre
            offset[2] = 0.0
            if np.linalg.norm(offset) > tolerance and pushes < max_pushes:
                observation = dataclasses.replace(observation, goal_flow=np.broadcast_to(
                    offset.astype(np.float32), flow.shape).copy())
                pushes += 1
                kind = "pre-flip push"
            else:
                kind = "flip"
        env.executor = flip_executor if kind == "flip" else push_executor
        action = planner.act(observation)
        obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        steps.append((kind, round(tilt), round(float(info["mean_flow_m"]), 3), bool(info["unreachable"])))
        done = terminated or truncated
    wins += bool(info["is_success"])
    print(json.dumps({"episode": i, "flip": "left" if episode.flip_rad > 0 else "right",
                      "success": bool(info["is_success"]), "final_flow_m": round(info["mean_flow_m"], 4),
                      "steps": steps}), flush=True)
print(json.dumps({"probe": "push-then-flip", "episodes": n, "tolerance_m": tolerance, "max_pushes": max_pushes,
                  "max_flip_x_m": None if np.isinf(max_flip_x) else max_flip_x,
                  "successes": wins}))
env.close()
