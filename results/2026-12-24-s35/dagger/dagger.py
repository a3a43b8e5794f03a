"""DAgger for the candidate ranker: the lookahead's labels on the states a ranker itself visits.

At every step the bundled policy proposes its candidates (legmanip.lookahead.lookahead_candidates: its pick, up to
five more reachable pairs 1.5 cm apart, its pick at half motion); each runs on an exact copy of the env
(LegManipEnv.snapshot()), which gives every candidate's true one-step outcome (the label). The episode then goes on
from the candidate that RANKER.pt (s34 rank_features.py's or rank_v3.py's MLP; "own" for the policy's own pick)
scores best (GATE_CM: only where it beats the policy's pick by that much predicted progress), so
the states are those the ranker visits, not the lookahead's: the data DAgger aggregates. The ranker sees only the
observation, so the episode outcomes are the deployable ranker's (the eval JSON), and the labels give its per-step
regret on its own states. LABELS=0 runs the chosen candidate alone (an eval of the ranker, about 7 times faster).
WALK=1: where no candidate is reachable, the robot first walks closer (not a step) and the policy proposes again.

  [TASK_SET="mesh_height_scale=0.4,1.0"] [GATE_CM=0] [LABELS=1] [WALK=0] python dagger.py TASK EPISODES SEED SPLIT RANKER.pt|own OUT_PREFIX
writes OUT_PREFIX.json (eval JSON), OUT_PREFIX.jsonl (a line per step: candidates' flows, the ranker's scores and
choice) and OUT_PREFIX.npz (s34 lookahead.py's DUMP layout, for rank_features.py, plus cand_next_options: how
many candidates each outcome leaves, 1 where nothing is reachable, 0 where the episode ended), saved after every
episode.
"""

import json
import os
import pathlib
import sys
import time
import types

import numpy as np
import torch

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "2026-12-24-s34" / "oracle"))

import pcpolicy  # noqa: E402
from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import (EpisodeOutcome, acting_stack, bundled_acting_settings, bundled_checkpoint,  # noqa: E402
                               make_policy, object_label, reset_to_episode, summarise)
from legmanip.geometry import yaw_of  # noqa: E402
from legmanip.long_horizon import LongPushRunner  # noqa: E402
from legmanip.lookahead import lookahead_candidates  # noqa: E402
from legmanip.tasks import episodes as episodes_of  # noqa: E402
from legmanip.tasks import parse_task_overrides  # noqa: E402
from rank_features import candidate_features as features_v2  # noqa: E402
from rank_v3 import candidate_features as features_v3  # noqa: E402

N_PAIRS = 6
WALK = os.environ.get("WALK", "0") == "1"
WALKER = types.SimpleNamespace(config=types.SimpleNamespace(walk_settle_s=0.3))
GATE_CM = float(os.environ.get("GATE_CM", "0"))
LABELS = os.environ.get("LABELS", "1") == "1"


def load_ranker(path: str, legs, motion_scale_m: float):
    """Returns score(obs, actions) -> (K,) predicted progress of the MLP at `path` (s34 rank_features.py's, or
    rank_v3.py's where it says features v3)."""
    saved = torch.load(path)
    candidate_features = features_v3 if saved.get("features") == "v3" else features_v2
    width = saved.get("width", 64)
    mlp = torch.nn.Sequential(torch.nn.Linear(saved["n_features"], width), torch.nn.ReLU(),
                              torch.nn.Linear(width, width), torch.nn.ReLU(), torch.nn.Linear(width, 1))
    mlp.load_state_dict(saved["model"])
    mlp.eval()

    def score(obs, actions):
        features = candidate_features(obs.object_points[None], obs.goal_flow[None],
                                      np.array([[a.point_index for a in actions]]),
                                      np.stack([a.motion for a in actions])[None],
                                      np.array([[legs.index(a.leg) for a in actions]]), motion_scale_m)
        with torch.no_grad():
            return mlp(torch.as_tensor(features))[0, :, 0].numpy()
    return score


def walk_closer(env: LegManipEnv) -> dict:
    """Walks the robot (legctl's trot, as `legmanip long-push` walks) to the pose that puts the object at the task's
    nominal place ahead, heading kept; returns the walk's record (fell, position_error_m)."""
    scene = env.scene
    base, pose = scene.base_pose(), scene.object_pose()
    yaw = yaw_of(base[:3, :3])
    rotation = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    target_xy = pose[:2, 3] - rotation @ np.array(env.task.object_xy)
    walk = LongPushRunner._walk(WALKER, scene, scene.executor_state["controller"], (*target_xy, yaw))
    env._observation = env._observe()
    return walk


def main():
    task, n, seed, split, ranker_path, prefix = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), *sys.argv[4:7]
    task_set = parse_task_overrides(os.environ.get("TASK_SET", "").split() or None)
    checkpoint = bundled_checkpoint(task, "ours")
    executor_settings, tip_shield = bundled_acting_settings(checkpoint)
    overrides = ((("object_split", split),) if task.startswith("multi") else ()) + task_set
    env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), task_overrides=overrides,
                                executor_overrides=executor_settings))
    legs = env.config.legs
    policy = make_policy("ours", task, checkpoint, seed, env.executor_config.motion_scale_m)
    proposer = acting_stack(policy, "ours", env, tip_shield=tip_shield, reach_filter=False).policy
    score = None if ranker_path == "own" else load_ranker(ranker_path, legs, env.executor_config.motion_scale_m)
    keys = ("object_points", "background_points", "goal_flow", "episode", "step", "flow_before", "cand_leg",
            "cand_point", "cand_motion", "cand_flow", "cand_unreachable", "cand_next_options", "cand_valid")
    records = {key: [] for key in keys}
    drawn = episodes_of(env.task, n, seed, object_names=env._object_names())
    outcomes, regrets, walks = [], [], []
    with open(prefix + ".jsonl", "w") as log:
        for i in range(n):
            started = time.perf_counter()
            _, info, episode = reset_to_episode(env, seed, i, drawn)
            current, steps, falls, unreachable = env, info["steps"], 0, 0
            done = info["is_success"] or info["fell"]
            while not done:
                # Score the candidates by the ranker
                obs, flow_before = current.observation, info["mean_flow_m"]
                proposed = lookahead_candidates(current, proposer, n_pairs=N_PAIRS)
                if WALK and len(proposed) == 1:
                    # A dead end: walk closer first (not a step), as s23's walk_after_unreachable.py walks
                    walk = walk_closer(current)
                    walks.append(walk)
                    if walk["fell"]:
                        info = dict(info, fell=True, is_success=False)
                        falls += 1
                        break
                    obs = current.observation
                    proposed = lookahead_candidates(current, proposer, n_pairs=N_PAIRS)
                scores = np.zeros(len(proposed)) if score is None else score(obs, proposed)
                k = int(np.argmax(scores))
                if 5 * (scores[k] - scores[0]) < GATE_CM:
                    k = 0
                # Label every candidate in a copy (LABELS=0: run only the chosen one, on the env itself)
                if not LABELS:
                    *_, terminated, truncated, info = current.step(pcpolicy.spaces.encode_action(proposed[k], legs))
                    done = terminated or truncated
                    flows = np.full(len(proposed), np.nan)
                    flows[k] = info["mean_flow_m"]
                    tried = None
                else:
                    tried = []
                    for action in proposed:
                        twin = current.snapshot()
                        *_, terminated, truncated, twin_info = twin.step(pcpolicy.spaces.encode_action(action, legs))
                        tried.append((twin, twin_info, terminated or truncated))
                    # How many candidates each outcome leaves the policy (1: nothing reachable, a dead end)
                    options = [0 if t[2] else len(lookahead_candidates(t[0], proposer, n_pairs=N_PAIRS))
                               for t in tried]
                    flows = np.array([t[1]["mean_flow_m"] for t in tried])
                    regrets.append(float(flows[k] - flows.min()))
                if tried is not None and len(proposed) > 1:
                    pad = N_PAIRS + 1 - len(proposed)
                    records["object_points"].append(obs.object_points.astype(np.float32))
                    records["background_points"].append(obs.background_points.astype(np.float32))
                    records["goal_flow"].append(obs.goal_flow.astype(np.float32))
                    records["episode"].append(i)
                    records["step"].append(steps)
                    records["flow_before"].append(flow_before)
                    records["cand_leg"].append([legs.index(a.leg) for a in proposed] + [0] * pad)
                    records["cand_point"].append([a.point_index for a in proposed] + [0] * pad)
                    records["cand_motion"].append(np.concatenate([np.stack([a.motion for a in proposed]),
                                                                  np.zeros((pad, 3))]).astype(np.float32))
                    records["cand_flow"].append(flows.tolist() + [np.nan] * pad)
                    records["cand_unreachable"].append([bool(t[1]["unreachable"]) for t in tried] + [True] * pad)
                    records["cand_next_options"].append(options + [0] * pad)
                    records["cand_valid"].append([True] * len(proposed) + [False] * pad)
                if tried is not None:
                    chosen, info, done = tried[k]
                    for twin, _, _ in tried:
                        if twin is not chosen:
                            twin.close()
                    if current is not env:
                        current.close()
                    current = chosen
                steps += 1
                falls += int(info["fell"])
                unreachable += int(info["unreachable"])
                log.write(json.dumps({"episode": i, "object": object_label(episode.obj), "step": steps - 1,
                                      "flow_before_cm": round(100 * flow_before, 2),
                                      "candidates_flow_cm": np.round(100 * flows, 2).tolist(),
                                      "predicted_cm": np.round(5 * scores, 2).tolist(), "chosen": k,
                                      "success": bool(info["is_success"])}) + "\n")
                log.flush()
            if current is not env:
                current.close()
            outcomes.append(EpisodeOutcome(index=i, object_name=object_label(episode.obj),
                                           success=bool(info["is_success"]), final_flow_m=info["mean_flow_m"],
                                           steps=steps, falls=falls, unreachable=unreachable,
                                           wall_s=time.perf_counter() - started))
            if LABELS:
                np.savez_compressed(prefix + ".npz", **{key: np.asarray(value) for key, value in records.items()})
            print(f"episode {i}: success={outcomes[-1].success} flow={info['mean_flow_m']:.3f} "
                  f"wall={outcomes[-1].wall_s:.0f}s", file=sys.stderr, flush=True)
    result = summarise(outcomes, task=task, method=f"ours (candidates by {ranker_path}; lookahead labels)",
                       sim="mujoco", fidelity="full", seed=seed, split=split, n_pairs=N_PAIRS,
                       task_set=dict(task_set) or None, gate_cm=GATE_CM, labels=LABELS, walk=WALK,
                       walks=len(walks), walk_falls=sum(bool(w["fell"]) for w in walks),
                       mean_step_regret_cm=round(100 * float(np.mean(regrets)), 3) if regrets else None)
    with open(prefix + ".json", "w") as f:
        json.dump(result, f, indent=1)
    env.close()


if __name__ == "__main__":
    main()
