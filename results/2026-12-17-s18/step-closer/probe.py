"""Upper-bound probe for an approach step in box-flip-push: after a step the controller reports unreachable, set the
standing robot straight ahead along its heading (lateral offset and heading kept) until the object is back at the
task's nominal distance ahead (TaskConfig.object_xy[0]), as a walk closer would; the unreachable step still counts.
Proxy, MuJoCo, the shipped flip policy behind the reachability filter, episodes 0..N-1 of seed 0.

    CROUCH=0.05 MODE=closer|none [SHIELD=0.035] python results/2026-12-17-s18/step-closer/probe.py N

SHIELD (m): wrap the policy in legmanip.tip_shield.TipShield with this contact height.
"""
import json
import os
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.geometry import make_transform, quat_to_matrix
from legmanip.tasks import episodes

n, mode, crouch = int(sys.argv[1]), os.environ.get("MODE", "closer"), float(os.environ.get("CROUCH", "0"))
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", crouch),)))
policy = make_policy("ours", "box-flip-push", None, 0, env.executor_config.motion_scale_m)
if os.environ.get("SHIELD"):
    from legmanip.tip_shield import TipShield

    policy = TipShield(policy, max_contact_height_m=float(os.environ["SHIELD"]))
policy = with_reach_filter(policy, "ours", env, True)
nominal_x = float(env.task.object_xy[0])


def step_closer() -> float:
    """Moves the standing robot forward so the object is nominal_x ahead; returns the distance moved (m)."""
    sim, scene = env.scene.sim, env.scene
    state = sim.state()
    rotation = quat_to_matrix(state.base_quat)
    ahead = (rotation.T @ (scene.object_pose()[:3, 3] - state.base_pos))[0]
    move = max(0.0, ahead - nominal_x)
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


for i, episode in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    done, moves, unreachable, flows = info["is_success"], [], 0, []
    while not done:
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(
            policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs))
        unreachable += int(info["unreachable"])
        flows.append(round(100 * info["mean_flow_m"], 1))
        done = term or trunc or info["fell"]
        if not done and info["unreachable"] and mode == "closer":
            moved = step_closer()
            if moved:
                moves.append(round(100 * moved, 1))
                obs = env._observation.to_dict()
    print(json.dumps({"episode": i, "success": bool(info["is_success"]), "flow_cm": flows, "unreachable": unreachable,
                      "moves_cm": moves, "fell": bool(info["fell"])}), flush=True)
