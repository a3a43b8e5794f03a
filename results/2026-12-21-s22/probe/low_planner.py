"""Probe: the planner pushing low and level (pcpolicy.PlanningPolicy(contact_height=HEIGHT, push_down=PUSH_DOWN)),
whole episodes as `legmanip eval --method planning` runs them, with the bundled multi policy's acts_with (contact
standoff 2.3 cm). MuJoCo, episodes 0..N-1 of SEED, held-out objects.

    HEIGHT=0.023 PUSH_DOWN=0 TASK=multi-push-fixed FIDELITY=proxy SEED=0 python results/2026-12-21-s22/probe/low_planner.py 40
"""
import json
import os
import sys
from collections import Counter

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import bundled_acting_settings, bundled_checkpoint, run_episodes, summarise

task, fidelity = os.environ.get("TASK", "multi-push-fixed"), os.environ.get("FIDELITY", "proxy")
seed, n = int(os.environ.get("SEED", "0")), int(sys.argv[1])
height, push_down = float(os.environ.get("HEIGHT", "0.023")), float(os.environ.get("PUSH_DOWN", "0"))
executor, _ = bundled_acting_settings(bundled_checkpoint(task, "ours"))
env = LegManipEnv(EnvConfig(task=task, fidelity=fidelity, legs=("FL", "FR"), executor_overrides=executor,
                            task_overrides=(("object_split", "test"),)))
planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=env.executor_config.motion_scale_m,
                                  contact_height=height, push_down=push_down)
outcomes = run_episodes(env, planner, n, seed)
result = summarise(outcomes, task=task, method="planning-low", sim="mujoco", fidelity=fidelity, seed=seed)
result["planner"] = {"contact_height_m": height, "push_down": push_down}
wins, seen = Counter(o.object_name for o in outcomes if o.success), Counter(o.object_name for o in outcomes)
result["by_object"] = {k: f"{wins[k]}/{v}" for k, v in sorted(seen.items())}
print(json.dumps(result))
