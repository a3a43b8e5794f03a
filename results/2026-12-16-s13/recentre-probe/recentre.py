"""Upper bound probe: before each push, set the standing robot back so the object sits at its nominal place in
front of the FL foot (same heading), as the paper's simulation places the robot; proxy fidelity only."""
import json, sys
import numpy as np
import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.methods import method_legs
from legmanip.tasks import episodes
from legmanip.geometry import make_transform, quat_to_matrix

method, task, n, mode = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
ckpt = sys.argv[5] if len(sys.argv) > 5 else None
over = (("object_split", "test"),) if task.startswith("multi") else ()
env = LegManipEnv(EnvConfig(task=task, sim="mujoco", fidelity="proxy", legs=method_legs(method), task_overrides=over))
policy = with_reach_filter(make_policy(method, task, ckpt, 0, env.executor_config.motion_scale_m), method, env, True)
nominal = np.array(env.task.object_xy)

def recentre():
    sim, scene = env.scene.sim, env.scene
    state = sim.state()
    R = quat_to_matrix(state.base_quat)
    obj = scene.object_pose()[:3, 3]
    rel = R.T @ (obj - state.base_pos)
    if mode == "far" and np.linalg.norm(rel[:2] - nominal) < 0.04:
        return False
    new_pos = np.array(state.base_pos, float)
    new_pos[:2] = obj[:2] - (R[:2, :2] @ nominal)
    q = scene.executor_state["stand_q"]
    sim.set_robot_state(new_pos, state.base_quat, q)
    pose = make_transform(R, new_pos)
    sim.hold_base(pose)
    scene.executor_state["stand_pose"] = pose
    for _ in range(50):
        env.executor._holding_step(sim)()
    env._observation = env._observe()
    return True

wins = 0
for i, ep in enumerate(episodes(env.task, n, 0, object_names=env._object_names())):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": ep})
    done, steps, moves, unr = info["is_success"], 0, 0, 0
    while not done:
        if steps > 0 and mode != "none":
            moves += recentre()
            obs = env._observation.to_dict()
        a = policy.act(pcpolicy.Observation.from_dict(obs))
        obs, r, term, trunc, info = env.step(pcpolicy.spaces.encode_action(a, env.config.legs))
        steps += 1; unr += info["unreachable"]
        done = term or trunc
    wins += info["is_success"]
    print(json.dumps(dict(episode=i, object=ep.obj.name, success=bool(info["is_success"]), flow=round(info["mean_flow_m"], 3), steps=steps, moves=moves, unreachable=unr)), flush=True)
print(json.dumps(dict(summary=True, method=method, task=task, mode=mode, success=wins, episodes=n)))
