"""Probe: the shipped flip policy flips (the env's policy-flip start phase, as `legmanip eval --start-phase
policy-flip` runs it), then the scripted low push (legmanip train's `low-push` prior: the planner pushing
horizontally 3 cm above the object's lowest point) does the pushing. A bound on what a learned push stage could do
after this flip. Proxy, MuJoCo, crouch 5 cm, episodes 0..N-1 of seed 0 (not redrawn).

    [MODE=closer] python results/2026-12-17-s18/scripted-push/probe.py N

MODE=closer: after an unreachable step, set the standing robot straight ahead to the nominal distance, as
results/2026-12-17-s18/step-closer/probe.py does (an upper bound for walking closer).
"""
import json
import os
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import bundled_checkpoint, reset_seed
from legmanip.flow import residual_tilt_deg
from legmanip.geometry import make_transform, quat_to_matrix
from legmanip.tasks import episodes
from legmanip.train import make_prior

n = int(sys.argv[1])
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", 0.05),), start_phase="policy-flip",
                            start_checkpoint=str(bundled_checkpoint("box-flip-push", "ours"))))
policy = make_prior("low-push", "box-flip-push", env.config.legs, None, 0, env.executor_config.motion_scale_m)
nominal_x, mode = float(env.task.object_xy[0]), os.environ.get("MODE", "none")


def step_closer() -> float:
    """Moves the standing robot forward so the object is nominal_x ahead; returns the distance moved (m)."""
    sim, scene = env.scene.sim, env.scene
    state = sim.state()
    rotation = quat_to_matrix(state.base_quat)
    move = max(0.0, (rotation.T @ (scene.object_pose()[:3, 3] - state.base_pos))[0] - nominal_x)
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


wins = 0
for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    flip_ok, done, tilts, flows, unreachable = info["start_phase_ok"], info["is_success"], [], [], 0
    while not done:
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(
            policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs))
        tilts.append(round(residual_tilt_deg(obs["object_points"], obs["goal_flow"]), 0))
        flows.append(round(100 * info["mean_flow_m"], 1))
        unreachable += int(info["unreachable"])
        done = term or trunc or info["fell"]
        if not done and info["unreachable"] and mode == "closer" and step_closer():
            obs = env._observation.to_dict()
    wins += bool(info["is_success"])
    print(json.dumps({"episode": i, "start_phase_ok": bool(flip_ok), "success": bool(info["is_success"]),
                      "tilt_deg": tilts, "flow_cm": flows, "unreachable": unreachable, "fell": bool(info["fell"])}),
          flush=True)
print(json.dumps({"summary": True, "success": wins, "episodes": n}))
