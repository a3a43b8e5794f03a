"""Probe: a privileged one-step lookahead on box-flip-push that counts a flip first. As `legmanip lookahead`
(the bundled flip policy's candidates, each run in a snapshot of the env), but the candidate kept is the one with
the least  mean flow + PENALTY_M * [the goal still tilts the object's up axis by more than 45 deg]  (a win first, a
fall last), so that a step which brings the goal face up beats one that only slides the box nearer. PENALTY_M=0
is `legmanip lookahead`'s greedy rule. Writes eval JSON to OUT and one line per step to OUT.jsonl.

    PENALTY_M=0.10 SEED=1 python flip_first.py 40 OUT.json
"""
import dataclasses
from pathlib import Path
import json
import os
import sys
import time

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (EpisodeOutcome, acting_stack, bundled_acting_settings, bundled_checkpoint_of_run,
                               component_versions, emit_json, make_policy, object_label, reset_to_episode, summarise)
from legmanip.lookahead import lookahead_candidates
from legmanip.tasks import episodes as episodes_of

task, n, out = "box-flip-push", int(sys.argv[1]), sys.argv[2]
penalty, seed = float(os.environ.get("PENALTY_M", "0.10")), int(os.environ.get("SEED", "1"))
bundled = bundled_checkpoint_of_run(task, "ours", None)
executor, tip_shield = bundled_acting_settings(bundled)
env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), executor_overrides=executor))
policy = make_policy("ours", task, bundled, seed, env.executor_config.motion_scale_m)
stack = acting_stack(policy, "ours", env, tip_shield=tip_shield, reach_filter=False)


def unflipped(e: LegManipEnv) -> bool:
    obs = e.observation
    return pcpolicy.goal_tilt_deg(obs.object_points, obs.goal_flow) > 45.0


def score(twin, info) -> float:
    if info["is_success"]:
        return -1.0
    if info["fell"]:
        return np.inf
    return info["mean_flow_m"] + penalty * unflipped(twin)


drawn = episodes_of(env.task, n, seed, object_names=env._object_names())
outcomes, lines = [], open(out + "l", "w")
for i in range(n):
    started = time.perf_counter()
    _, info, episode = reset_to_episode(env, seed, i, drawn)
    current, steps, falls, unreachable, done = env, info["steps"], 0, 0, info["is_success"] or info["fell"]
    while not done:
        tried = []
        for candidate in lookahead_candidates(current, stack.policy):
            twin = current.snapshot()
            *_, terminated, truncated, twin_info = twin.step(pcpolicy.spaces.encode_action(candidate, env.config.legs))
            tried.append((twin, twin_info, terminated or truncated))
        scores = [score(t, inf) for t, inf, _ in tried]
        k = int(np.argmin(scores))
        lines.write(json.dumps({"episode": i, "step": steps, "flow_before_cm": round(100 * info["mean_flow_m"], 2),
                                "flows_cm": [round(100 * t[1]["mean_flow_m"], 2) for t in tried],
                                "unflipped": [bool(unflipped(t[0])) for t in tried], "chosen": k}) + "\n")
        lines.flush()
        chosen, info, done = tried[k]
        for twin, _, _ in tried:
            if twin is not chosen:
                twin.close()
        if current is not env:
            current.close()
        current = chosen
        steps, falls, unreachable = steps + 1, falls + int(info["fell"]), unreachable + int(info["unreachable"])
    if current is not env:
        current.close()
    outcomes.append(EpisodeOutcome(index=i, object_name=object_label(episode.obj), success=bool(info["is_success"]),
                                   final_flow_m=info["mean_flow_m"], steps=steps, falls=falls,
                                   unreachable=unreachable, wall_s=time.perf_counter() - started))
    print(f"episode {i}: success={outcomes[-1].success} flow={outcomes[-1].final_flow_m:.3f}", file=sys.stderr,
          flush=True)
result = summarise(outcomes, task=task, method="ours", sim="mujoco", fidelity="full", seed=seed, split=None,
                   checkpoint=None, bundled_checkpoint=bundled.name, reach_filter=True,
                   executor_overrides=dict(executor) or None, executor=dataclasses.asdict(env.executor_config),
                   versions=component_versions(), tip_shield=stack.shield.constraint.settings() | stack.shield.stats(),
                   lookahead={"privileged": True, "flip_penalty_m": penalty})
emit_json(result, compact=True, out=Path(out))
