"""A ceiling probe: the bundled policy with the true simulator as a one-step model (not a deployable method).

At every step the bundled policy proposes candidates, each is run on an exact copy of the whole env (simulator,
controller, executor), and the one that leaves the object nearest its goal is kept; the episode goes on from that
copy. The candidates are the policy's own pick (the reachability filter's: the best-ranked reachable pair of the top 64), the next
best-ranked reachable pairs whose contacts lie at least MIN_GAP_M from those already kept (up to N_PAIRS in all), and
the policy's pick with its motion halved. So it measures how much of the loss is the policy's choice among what it
already proposes, and how much remains when the choice is perfect for one step.

Acts as eval acts otherwise (bundled policy, its acts_with, MuJoCo, full fidelity, held-out objects on the multi
tasks; the same episodes as `legmanip eval --seed SEED`).
  python results/2026-12-24-s34/oracle/lookahead.py TASK EPISODES SEED OUT_PREFIX [N_PAIRS] [FIRST] [SPLIT]
writes OUT_PREFIX.jsonl (a line per step) and OUT_PREFIX.json (eval JSON, per-episode records). SPLIT (default
test on the multi tasks) "train" draws the training objects; DUMP=1 also writes OUT_PREFIX.npz: every step's
observation, its candidates (leg index, point index, motion in [-1, 1]) and each one's flow after (m), for
learning to rank them. ADVANCE=own goes on from the policy's own pick instead of the best candidate (states as the
policy visits them; the eval JSON is then the policy's own); TASK_SET="name=lo,hi ..." sets task fields as
`legmanip train --task-set` does (e.g. mesh_height_scale=0.4,1.0).

An exact copy: copy.deepcopy of the LegManipEnv, sharing what holds no episode state (the GL renderers, legctl's
kinematics wrapper, piqp's solver objects, which are refilled in full before every solve, and threadpoolctl's
handle). Checked: a copy and its original stepped with the same action end with identical object poses and
observations (see README).
"""

import copy
import json
import os
import sys
import time
import types

import numpy as np
import piqp
import threadpoolctl

import legctl.model
import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (EpisodeOutcome, acting_stack, bundled_acting_settings, bundled_checkpoint,
                               make_policy, object_label, reset_to_episode, summarise)
from legmanip.reach_filter import scored_maps
from legmanip.tasks import episodes as episodes_of
from legmanip.tasks import parse_task_overrides

for shared in (types.ModuleType, piqp.DenseSolver, threadpoolctl.ThreadpoolController):
    copy._deepcopy_dispatch[shared] = lambda x, memo: x
legctl.model.RobotModel.__deepcopy__ = lambda self, memo: self

MIN_GAP_M = 0.015
RANKED = 256  # how far down the critic ranking to look for reachable pairs
FILTER_RANKS = 64  # ReachabilityFilter's max_candidates


def snapshot(env: LegManipEnv) -> LegManipEnv:
    """Returns an exact copy of `env` mid-episode; it renders with `env`'s renderers."""
    sim = env.scene.sim
    renderers, sim._renderers = sim._renderers, {}
    try:
        twin = copy.deepcopy(env)
    finally:
        sim._renderers = renderers
    twin.scene.sim._renderers = renderers
    return twin


def candidates(env: LegManipEnv, ranker, n_pairs: int) -> list[pcpolicy.Action]:
    """The policy's pick first, then diverse lower-ranked reachable pairs, then the pick with half its motion."""
    obs = env.observation
    scores, motions = scored_maps(ranker, obs)
    legs = ranker.legs
    order = np.argsort(-scores, axis=None, kind="stable")[:RANKED]
    order = order[np.isfinite(scores.ravel()[order])]
    pairs = np.stack(np.unravel_index(order, scores.shape), axis=1)
    ok = np.zeros(len(pairs), dtype=bool)
    for leg in np.unique(pairs[:, 1]):
        rows = pairs[:, 1] == leg
        ok[rows] = env.reachable_actions(legs[int(leg)], pairs[rows, 0], motions[pairs[rows, 0], leg])
    points = obs.object_points
    # The policy's pick exactly as the reachability filter makes it: the first reachable pair of the top
    # FILTER_RANKS, else the top pair (refused when executed).
    first_ok = np.flatnonzero(ok[:FILTER_RANKS])
    if not len(first_ok):
        point, leg = pairs[0]
        return [pcpolicy.Action(leg=legs[int(leg)], point_index=int(point), motion=motions[point, leg])]
    kept: list[tuple[int, int]] = [tuple(int(x) for x in pairs[first_ok[0]])]
    for point, leg in pairs[ok]:
        if all(np.linalg.norm(points[point] - points[p]) >= MIN_GAP_M for p, _ in kept):
            kept.append((int(point), int(leg)))
        if len(kept) == n_pairs:
            break
    actions = [pcpolicy.Action(leg=legs[leg], point_index=p, motion=motions[p, leg]) for p, leg in kept]
    first = actions[0]
    actions.append(pcpolicy.Action(leg=first.leg, point_index=first.point_index, motion=0.5 * first.motion))
    return actions


def main() -> None:
    task, n, seed, prefix = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    n_pairs = int(sys.argv[5]) if len(sys.argv) > 5 else 6
    first = int(sys.argv[6]) if len(sys.argv) > 6 else 0
    split = sys.argv[7] if len(sys.argv) > 7 else "test"
    dump = os.environ.get("DUMP") == "1"
    advance_own = os.environ.get("ADVANCE", "best") == "own"
    task_set = parse_task_overrides(os.environ.get("TASK_SET", "").split() or None)
    records = {key: [] for key in ("object_points", "background_points", "goal_flow", "episode", "step",
                                   "flow_before", "cand_leg", "cand_point", "cand_motion", "cand_flow",
                                   "cand_unreachable", "cand_valid")}
    checkpoint = bundled_checkpoint(task, "ours")
    executor_settings, tip_shield = bundled_acting_settings(checkpoint)
    overrides = ((("object_split", split),) if task.startswith("multi") else ()) + task_set
    base = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), task_overrides=overrides,
                                 executor_overrides=executor_settings))
    policy = make_policy("ours", task, checkpoint, seed, base.executor_config.motion_scale_m)
    stack = acting_stack(policy, "ours", base, tip_shield=tip_shield, reach_filter=True)
    ranker = stack.policy.policy  # what the reachability filter ranks by (the shield where it is on)
    drawn = episodes_of(base.task, first + n, seed, object_names=base._object_names())
    outcomes = []
    with open(prefix + ".jsonl", "a") as log:
        for i in range(first, first + n):
            started = time.perf_counter()
            _, info, episode = reset_to_episode(base, seed, i, drawn)
            env, steps, falls, unreachable = base, info["steps"], 0, 0
            done = info["is_success"] or info["fell"]
            while not done:
                flow_before = info["mean_flow_m"]
                tried = []
                proposed = candidates(env, ranker, n_pairs)
                obs_now = env.observation
                for k, action in enumerate(proposed):
                    twin = snapshot(env)
                    _, _, terminated, truncated, twin_info = twin.step(
                        pcpolicy.spaces.encode_action(action, env.config.legs))
                    score = np.inf if twin_info["fell"] else twin_info["mean_flow_m"]
                    score = -1.0 if twin_info["is_success"] else score
                    tried.append((score, k, twin, twin_info, terminated or truncated))
                if dump and len(proposed) > 1:
                    width = n_pairs + 1
                    pad = width - len(proposed)
                    records["object_points"].append(obs_now.object_points.astype(np.float32))
                    records["background_points"].append(obs_now.background_points.astype(np.float32))
                    records["goal_flow"].append(obs_now.goal_flow.astype(np.float32))
                    records["episode"].append(i)
                    records["step"].append(steps)
                    records["flow_before"].append(flow_before)
                    records["cand_leg"].append([env.config.legs.index(a.leg) for a in proposed] + [0] * pad)
                    records["cand_point"].append([a.point_index for a in proposed] + [0] * pad)
                    records["cand_motion"].append(np.concatenate([np.stack([a.motion for a in proposed]),
                                                                  np.zeros((pad, 3))]).astype(np.float32))
                    records["cand_flow"].append([t[3]["mean_flow_m"] for t in tried] + [np.nan] * pad)
                    records["cand_unreachable"].append([bool(t[3]["unreachable"]) for t in tried] + [True] * pad)
                    records["cand_valid"].append([True] * len(proposed) + [False] * pad)
                best = tried[0] if advance_own else min(tried, key=lambda t: (t[0], t[1]))
                _, k, env, info, done = best
                steps += 1
                falls += int(info["fell"])
                unreachable += int(info["unreachable"])
                log.write(json.dumps({"episode": i, "object": object_label(episode.obj), "step": steps - 1,
                                      "flow_before_cm": round(100 * flow_before, 2),
                                      "candidates_flow_cm": [round(100 * t[3]["mean_flow_m"], 2) for t in tried],
                                      "candidates_unreachable": [bool(t[3]["unreachable"]) for t in tried],
                                      "chosen": k, "flow_after_cm": round(100 * info["mean_flow_m"], 2),
                                      "success": bool(info["is_success"])}) + "\n")
                log.flush()
            outcomes.append(EpisodeOutcome(index=i, object_name=object_label(episode.obj),
                                           success=bool(info["is_success"]), final_flow_m=info["mean_flow_m"],
                                           steps=steps, falls=falls, unreachable=unreachable,
                                           wall_s=time.perf_counter() - started, start_phase_ok=None))
            if dump:
                np.savez_compressed(prefix + ".npz", **{key: np.asarray(value) for key, value in records.items()})
            print(f"episode {i}: success={outcomes[-1].success} flow={info['mean_flow_m']:.3f} "
                  f"wall={outcomes[-1].wall_s:.0f}s", file=sys.stderr, flush=True)
    result = summarise(outcomes, task=task, method="ours (one-step lookahead in the true simulator)", sim="mujoco",
                       fidelity="full", seed=seed, n_pairs=n_pairs, first_episode=first)
    with open(prefix + ".json", "w") as f:
        json.dump(result, f, indent=1)
    base.close()


if __name__ == "__main__":
    main()
