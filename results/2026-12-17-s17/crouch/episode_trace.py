"""Probe: one box-flip-push episode of a method at full fidelity (MuJoCo, seed 0, as `legmanip eval` draws it),
step by step: the primitive's outcome, the controller's crouch, the trunk height and tilt during the step.

    python results/2026-12-17-s17/crouch/episode_trace.py METHOD EPISODE CROUCH_M
"""
import json
import sys

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed, with_reach_filter
from legmanip.tasks import episodes

method, index, crouch = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="full", legs=("FL", "FR"),
                            executor_overrides=(("reach_crouch_m", crouch),)))
policy = with_reach_filter(make_policy(method, "box-flip-push", None, 0, env.executor_config.motion_scale_m),
                           method, env, True)
episode = list(episodes(env.task, index + 1, 0))[index]
obs, info = env.reset(seed=reset_seed(0, index), options={"episode": episode})
sim = env.scene.sim
original_step = sim.step
trace = {"min_z": np.inf, "max_tilt_deg": 0.0}


def traced_step(tau):
    original_step(tau)
    state = sim.state()
    w, x, y, z = state.base_quat
    tilt = np.degrees(np.arccos(np.clip(1 - 2 * (x * x + y * y), -1, 1)))
    trace["min_z"] = min(trace["min_z"], float(state.base_pos[2]))
    trace["max_tilt_deg"] = max(trace["max_tilt_deg"], float(tilt))


sim.step = traced_step
done, k = info["is_success"], 0
while not done:
    trace.update(min_z=np.inf, max_tilt_deg=0.0)
    action = policy.act(pcpolicy.Observation.from_dict(obs))
    contact = np.asarray(obs["object_points"][action.point_index], dtype=float)
    obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
    print(json.dumps({"step": k, "leg": action.leg, "contact_base_cm": np.round(100 * contact, 1).tolist(),
                      "motion": np.round(np.asarray(action.motion, dtype=float), 2).tolist(),
                      "flow_cm": round(100 * info["mean_flow_m"], 1), "unreachable": info["unreachable"],
                      "fell": info["fell"], "crouch_cm": round(100 * env.scene.executor_state["controller"].crouch, 1),
                      "min_trunk_z": round(trace["min_z"], 3), "max_tilt_deg": round(trace["max_tilt_deg"], 1),
                      "reason": info["primitive"]["reason"][:90]}), flush=True)
    k += 1
    done = term or trunc
