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

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "tools"))

from flip_trace import CloserFirst, step_closer, trace_episode  # noqa: E402

from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import bundled_checkpoint, make_policy  # noqa: E402
from legmanip.reach_filter import ReachabilityFilter  # noqa: E402
from legmanip.tasks import episodes  # noqa: E402

MODE = os.environ.get("MODE", "place")
TASK = os.environ.get("TASK", "multi-push-random")
SEED = 0  # tools/flip_trace.trace_episode replays seed 0's resets


n = int(sys.argv[1])
env = LegManipEnv(EnvConfig(task=TASK, fidelity="proxy", legs=("FL", "FR"), task_overrides=(("object_split", "test"),),
                            executor_overrides=(("contact_standoff_m", 0.023),)))
checkpoint = bundled_checkpoint(TASK, "ours")
learned = make_policy("ours", TASK, None, 0, env.executor_config.motion_scale_m)
# MODE=ahead: tools/flip_trace.step_closer along the heading; place: also sideways; none: never moves
move = None if MODE == "none" else (lambda env: step_closer(env, lateral=MODE == "place"))
policy = CloserFirst(ReachabilityFilter(learned, env), env, move)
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
