"""Shared by the box-flip-push stage probes (results/2026-12-17-s17/crouch/flip_stage_ours.py and session 18's
shield-flow, step-closer and scripted-push probes): one episode's trace, and the step-closer upper bound.

A probe imports it with `sys.path.insert(0, <repo>/tools)`; nothing in the packages depends on it.
"""

from __future__ import annotations

import numpy as np

import pcpolicy
from legmanip.evaluate import reset_seed
from legmanip.flow import residual_tilt_deg
from legmanip.geometry import make_transform, quat_to_matrix


def trace_episode(env, policy, index: int, episode, *, after_step=None) -> dict:
    """Runs episode `index` of seed 0 (`episode`, as tasks.episodes draws it) with `policy`; returns the residual
    tilt (deg) and mean flow (cm) after every step, the unreachable steps, whether it fell and succeeded, and the
    start phase's outcome. `after_step(info)`, when given, runs after each step that does not end the episode and
    returns True when it changed the scene (the observation is then read again)."""
    obs, info = env.reset(seed=reset_seed(0, index), options={"episode": episode})
    start_ok, done = info.get("start_phase_ok"), info["is_success"]
    tilts, flows, unreachable = [], [], 0
    while not done:
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(
            policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs))
        tilts.append(round(residual_tilt_deg(obs["object_points"], obs["goal_flow"]), 0))
        flows.append(round(100 * info["mean_flow_m"], 1))
        unreachable += int(info["unreachable"])
        done = term or trunc or info["fell"]
        if not done and after_step is not None and after_step(info):
            obs = env._observation.to_dict()
    row = {"episode": index, "success": bool(info["is_success"]), "tilt_deg": tilts, "flow_cm": flows,
           "unreachable": unreachable, "fell": bool(info["fell"])}
    if start_ok is not None:
        row["start_phase_ok"] = bool(start_ok)
    return row


def step_closer(env) -> float:
    """Sets the standing robot straight ahead along its heading (lateral offset and heading kept) until the object
    is the task's nominal distance ahead (TaskConfig.object_xy[0]), as a walk closer would (proxy: the held trunk
    moves); returns the distance moved (m), 0 when the object is within 1 cm of it or nearer."""
    sim, scene = env.scene.sim, env.scene
    state = sim.state()
    rotation = quat_to_matrix(state.base_quat)
    ahead = (rotation.T @ (scene.object_pose()[:3, 3] - state.base_pos))[0]
    move = max(0.0, ahead - float(env.task.object_xy[0]))
    if move < 0.01:
        return 0.0
    position = np.array(state.base_pos, float) + move * rotation[:, 0] * np.array([1.0, 1.0, 0.0])
    sim.set_robot_state(position, state.base_quat, scene.executor_state["stand_q"])
    pose = make_transform(rotation, position)
    sim.hold_base(pose)
    scene.executor_state["stand_pose"] = pose
    for _ in range(50):
        env.executor._holding_step(sim)()
    env._observation = env._observe()
    return move
