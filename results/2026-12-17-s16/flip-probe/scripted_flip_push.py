"""Probe: the planner with a lifted flip and low pushes on the whole box-flip-push task (proxy, MuJoCo, episodes
0..N-1 of seed 0, as `legmanip eval` runs them). The flip runs with the task's 3.5 cm approach clearance; the pushes
(once the residual tilt is under 30 deg) with the straight approach, as in the start-phase evaluations.

    python results/2026-12-17-s16/flip-probe/scripted_flip_push.py N FLIP_LIFT CONTACT_HEIGHT_M [same]

With `same`, every step runs with the task's executor (the 3.5 cm clearance), as `legmanip eval` does.
FIDELITY (env var, default proxy): proxy or full.
"""
import dataclasses
import json
import os
import sys

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv, make_executor
from legmanip.evaluate import EpisodeOutcome, reset_seed, summarise
from legmanip.flow import residual_tilt_deg
from legmanip.tasks import episodes

n, lift, height = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3])
same = len(sys.argv) > 4 and sys.argv[4] == "same"
fidelity = os.environ.get("FIDELITY", "proxy")
env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity=fidelity, legs=("FL", "FR")))
policy = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=env.executor_config.motion_scale_m,
                                 flip_lift=lift, contact_height=height, push_down=0.0)
flip_executor = env.executor
push_executor = (flip_executor if same else
                 make_executor(fidelity, dataclasses.replace(env.executor_config, approach_clearance_m=0.0)))
outcomes = []
for i, episode in enumerate(episodes(env.task, n, 0)):
    env.executor = flip_executor
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": episode})
    done, steps, unreachable, flows = info["is_success"], 0, 0, [round(100 * info["mean_flow_m"], 1)]
    while not done:
        tilt = residual_tilt_deg(obs["object_points"], obs["goal_flow"])
        env.executor = flip_executor if tilt > 30.0 else push_executor
        action = policy.act(pcpolicy.Observation.from_dict(obs))
        obs, _, term, trunc, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
        steps += 1
        unreachable += info["unreachable"]
        flows.append(round(100 * info["mean_flow_m"], 1))
        done = term or trunc
    outcomes.append(EpisodeOutcome(index=i, object_name="box", success=bool(info["is_success"]),
                                   final_flow_m=info["mean_flow_m"], steps=steps, falls=0, unreachable=unreachable,
                                   wall_s=0.0))
    print(json.dumps({"episode": i, "success": bool(info["is_success"]), "flow_cm": flows, "unreachable": unreachable}),
          flush=True)
result = summarise(outcomes, flip_lift=lift, contact_height_m=height, one_executor=same, fidelity=fidelity)
print(json.dumps({k: result[k] for k in ("fidelity", "flip_lift", "contact_height_m", "one_executor", "episodes", "success_rate", "ci95",
                                         "mean_final_flow_m", "unreachable")}))
