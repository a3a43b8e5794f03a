"""Shared by the box-flip-push stage probes (results/2026-12-17-s17/crouch/flip_stage_ours.py and session 18's
shield-flow, step-closer and scripted-push probes): one episode's trace, and the step-closer upper bound
(step_closer, CloserFirst; also used by results/2026-12-18-s19/shield-train/closer_first.py and
results/2026-12-21-s23/closer/multi_closer.py).

A probe imports it with `sys.path.insert(0, <repo>/tools)`; nothing in the packages depends on it.
"""

from __future__ import annotations

import numpy as np

import pcpolicy
from legmanip.evaluate import reset_seed
from legmanip.flow import residual_tilt_deg
from legmanip.geometry import make_transform, quat_to_matrix
from legmanip.perception import PerceptionError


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


def step_closer(env, lateral: bool = False) -> float:
    """Sets the standing robot straight ahead along its heading (heading kept) until the object is the task's
    nominal distance ahead (TaskConfig.object_xy[0]), and with `lateral` also sideways until it is at the task's
    nominal lateral place (object_xy[1]), as a walk closer would (proxy: the held trunk moves); returns the distance
    moved (m), 0 when the object is within 1 cm of that place, or nearer ahead and not `lateral`."""
    sim, scene = env.scene.sim, env.scene
    state = sim.state()
    rotation = quat_to_matrix(state.base_quat)
    local = rotation.T @ (scene.object_pose()[:3, 3] - state.base_pos)
    nominal = np.asarray(env.task.object_xy, dtype=float)
    shift = np.array([max(0.0, local[0] - nominal[0]), local[1] - nominal[1] if lateral else 0.0])
    if np.linalg.norm(shift) < 0.01:
        return 0.0
    position = np.array(state.base_pos, float) + (rotation[:, :2] @ shift) * np.array([1.0, 1.0, 0.0])
    sim.set_robot_state(position, state.base_quat, scene.executor_state["stand_q"])
    pose = make_transform(rotation, position)
    sim.hold_base(pose)
    scene.executor_state["stand_pose"] = pose
    for _ in range(50):
        env.executor._holding_step(sim)()
    env._observation = env._observe()
    return float(np.linalg.norm(shift))


class CloserFirst(pcpolicy.PointCloudPolicy):
    """Wraps a ReachabilityFilter: when it finds no reachable pair, moves the robot with `move(env) -> metres`
    (e.g. step_closer) and chooses again in the same step; where the camera then loses the object, puts the robot
    back and keeps the first choice. `moves` lists each move (cm), `lost` counts the refused ones; move=None never
    moves (the plain filter, with the same counters)."""

    def __init__(self, filtered, env, move=step_closer):
        self.filtered, self.env, self.move, self.legs, self.moves, self.lost = filtered, env, move, filtered.legs, [], 0

    def act(self, observation):
        before = self.filtered.exhausted
        action = self.filtered.act(observation)
        if self.move is not None and self.filtered.exhausted > before:
            sim, scene = self.env.scene.sim, self.env.scene
            state, pose = sim.state(), scene.executor_state["stand_pose"]
            try:
                moved = self.move(self.env)
            except PerceptionError:  # so close the camera loses the object: stay where it was
                sim.set_robot_state(state.base_pos, state.base_quat, scene.executor_state["stand_q"])
                sim.hold_base(pose)
                scene.executor_state["stand_pose"] = pose
                self.lost += 1
                return action
            if moved > 0.0:
                self.moves.append(round(100 * moved, 1))
                action = self.filtered.act(pcpolicy.Observation.from_dict(self.env._observation.to_dict()))
        return action
