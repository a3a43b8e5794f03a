"""Probe (upper bound for the paper's "if the object is out of reach, the controller moves the robot closer", done as
the paper's simulation places the robot): on a multi task with the bundled multi policy (its acts_with standoff),
behind the reachability filter; when no pair is reachable, set the standing robot so that the object sits at the
task's nominal place ahead (MODE=ahead: along the heading only; MODE=place: ahead and sideways, heading kept) and choose
again in the same step. MODE=none: plain eval (the filter's choice, unreachable steps spent). Proxy fidelity only
(the held trunk is moved). Episodes 0..N-1 of seed 0 (as legmanip eval draws them); TASK (default multi-push-random).

    MODE=place python results/2026-12-21-s23/closer/multi_closer.py 40
"""
import json
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import trace_episode  # noqa: E402

import pcpolicy  # noqa: E402
from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import bundled_checkpoint, make_policy  # noqa: E402
from legmanip.geometry import make_transform, quat_to_matrix  # noqa: E402
from legmanip.perception import PerceptionError  # noqa: E402
from legmanip.reach_filter import ReachabilityFilter  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402

MODE = os.environ.get("MODE", "place")
TASK = os.environ.get("TASK", "multi-push-random")
SEED = 0  # tools/flip_trace.trace_episode replays seed 0's resets


def place_robot(env, lateral: bool) -> float:
    """Sets the standing robot (heading kept) so that the object is at the task's nominal place ahead (and aside,
    where `lateral`); returns the distance moved (m), 0 when it is within 1 cm already or would have to go back."""
    sim, scene = env.scene.sim, env.scene
    state = sim.state()
    rotation = quat_to_matrix(state.base_quat)
    local = rotation.T @ (scene.object_pose()[:3, 3] - state.base_pos)
    nominal = np.array(env.task.object_xy)
    shift = np.array([max(0.0, local[0] - nominal[0]), local[1] - nominal[1] if lateral else 0.0])
    if np.linalg.norm(shift) < 0.01:
        return 0.0
    position = np.array(state.base_pos, float) + rotation[:, :2] @ shift * np.array([1.0, 1.0, 0.0])
    sim.set_robot_state(position, state.base_quat, scene.executor_state["stand_q"])
    pose = make_transform(rotation, position)
    sim.hold_base(pose)
    scene.executor_state["stand_pose"] = pose
    for _ in range(50):
        env.executor._holding_step(sim)()
    env._observation = env._observe()
    return float(np.linalg.norm(shift))


class CloserFirst(pcpolicy.PointCloudPolicy):
    def __init__(self, filtered, env):
        self.filtered, self.env, self.legs, self.moves, self.lost = filtered, env, filtered.legs, [], 0

    def act(self, observation):
        before = self.filtered.exhausted
        action = self.filtered.act(observation)
        if MODE != "none" and self.filtered.exhausted > before:
            sim, scene = self.env.scene.sim, self.env.scene
            state, pose = sim.state(), scene.executor_state["stand_pose"]
            try:
                move = place_robot(self.env, lateral=MODE == "place")
            except PerceptionError:  # so close the camera loses the object: stay where it was
                sim.set_robot_state(state.base_pos, state.base_quat, scene.executor_state["stand_q"])
                sim.hold_base(pose)
                scene.executor_state["stand_pose"] = pose
                self.lost += 1
                return action
            if move > 0.0:
                self.moves.append(round(100 * move, 1))
                action = self.filtered.act(pcpolicy.Observation.from_dict(self.env._observation.to_dict()))
        return action


n = int(sys.argv[1])
env = LegManipEnv(EnvConfig(task=TASK, fidelity="proxy", legs=("FL", "FR"), task_overrides=(("object_split", "test"),),
                            executor_overrides=(("contact_standoff_m", 0.023),)))
checkpoint = bundled_checkpoint(TASK, "ours")
learned = make_policy("ours", TASK, None, 0, env.executor_config.motion_scale_m)
policy = CloserFirst(ReachabilityFilter(learned, env), env)
successes = unreachable = 0
for i, episode in enumerate(episodes(env.task, n, SEED, object_names=env._object_names())):
    trace = trace_episode(env, policy, i, episode)
    trace["object"] = episode.obj.name
    successes += trace["success"]
    unreachable += trace["unreachable"]
    print(json.dumps(trace), flush=True)
print(json.dumps({"summary": {"success": successes, "episodes": n, "unreachable_steps": unreachable,
                              "moves": len(policy.moves), "moves_refused_lost_sight": policy.lost,
                              "median_move_cm": sorted(policy.moves)[len(policy.moves) // 2] if policy.moves else None},
                  "mode": MODE, "task": TASK, "seed": SEED, "checkpoint": str(checkpoint)}))
