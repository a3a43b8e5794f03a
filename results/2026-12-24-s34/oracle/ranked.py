"""Acting with a learned ranker (rank_train.py) over the policy's candidates (lookahead.py's set: its own pick,
diverse lower-ranked reachable pairs, its pick at half motion); deployable: the ranker sees only the observation.

The bundled policy proposes; the ranker (rank_train.py's critic copy, or rank_features.py's MLP on candidate
features: RANKER.pt holds one or the other) scores each candidate's one-step progress. MODE "ranker" executes the
candidate with the best score; "own" the policy's pick (a check that this loop reproduces eval).

  python results/2026-12-24-s34/oracle/ranked.py TASK EPISODES SEED OUT_PREFIX RANKER.pt [MODE] [N_PAIRS]
writes OUT_PREFIX.json (eval JSON) and OUT_PREFIX.jsonl (a line per step).
"""

import json
import pathlib
import sys
import time

import numpy as np
import torch

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import pcpolicy  # noqa: E402
from lookahead import candidates  # noqa: E402
from rank_features import candidate_features  # noqa: E402
from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import (EpisodeOutcome, acting_stack, bundled_acting_settings, bundled_checkpoint,  # noqa: E402
                               make_policy, object_label, reset_to_episode, summarise)
from legmanip.tasks import episodes as episodes_of  # noqa: E402
from pcpolicy.maps import observation_indices, observation_to_tensors, prepare_inputs  # noqa: E402


@torch.no_grad()
def predicted_progress(critic, config, obs: pcpolicy.Observation, actions, legs) -> np.ndarray:
    tensors = observation_to_tensors({"object_points": obs.object_points[None],
                                      "background_points": obs.background_points[None],
                                      "goal_flow": obs.goal_flow[None]})
    indices = observation_indices(tensors, config.network)
    inputs = prepare_inputs(tensors, config.network.flow_scale)
    points = torch.as_tensor([[a.point_index for a in actions]], dtype=torch.long)
    features = critic.point_features(inputs, indices, targets=points)[0]
    motion = torch.as_tensor(np.stack([a.motion for a in actions]), dtype=torch.float32)
    leg = torch.as_tensor([legs.index(a.leg) for a in actions], dtype=torch.long)
    return critic.q_at(features, motion, leg)[0].numpy()


def main():
    task, n, seed, prefix, ranker_path = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
    mode = sys.argv[6] if len(sys.argv) > 6 else "ranker"
    n_pairs = int(sys.argv[7]) if len(sys.argv) > 7 else 6
    if mode not in ("ranker", "own"):
        raise ValueError(f"MODE must be ranker or own, got {mode!r}")
    checkpoint = bundled_checkpoint(task, "ours")
    executor_settings, tip_shield = bundled_acting_settings(checkpoint)
    overrides = (("object_split", "test"),) if task.startswith("multi") else ()
    env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), task_overrides=overrides,
                                executor_overrides=executor_settings))
    policy = make_policy("ours", task, checkpoint, seed, env.executor_config.motion_scale_m)
    saved = torch.load(ranker_path)
    if "model" in saved:  # rank_features.py's MLP
        mlp = torch.nn.Sequential(torch.nn.Linear(saved["n_features"], 64), torch.nn.ReLU(), torch.nn.Linear(64, 64),
                                  torch.nn.ReLU(), torch.nn.Linear(64, 1))
        mlp.load_state_dict(saved["model"])
        mlp.eval()

        def score(obs, actions):
            features = candidate_features(
                obs.object_points[None], obs.goal_flow[None], np.array([[a.point_index for a in actions]]),
                np.stack([a.motion for a in actions])[None], np.array([[env.config.legs.index(a.leg) for a in actions]]),
                env.executor_config.motion_scale_m)
            with torch.no_grad():
                return mlp(torch.as_tensor(features))[0, :, 0].numpy()
    else:
        ranker_policy = pcpolicy.Policy.from_checkpoint(checkpoint)
        ranker_policy.critic.load_state_dict(saved["critic"])
        critic = ranker_policy.critic.eval()

        def score(obs, actions):
            return predicted_progress(critic, ranker_policy.config, obs, actions, env.config.legs)
    stack = acting_stack(policy, "ours", env, tip_shield=tip_shield, reach_filter=True)
    proposer = stack.policy.policy
    drawn = episodes_of(env.task, n, seed, object_names=env._object_names())
    outcomes = []
    with open(prefix + ".jsonl", "w") as log:
        for i in range(n):
            started = time.perf_counter()
            _, info, episode = reset_to_episode(env, seed, i, drawn)
            steps, falls, unreachable = info["steps"], 0, 0
            done = info["is_success"] or info["fell"]
            while not done:
                proposed = candidates(env, proposer, n_pairs)
                scores = score(env.observation, proposed)
                k = int(np.argmax(scores)) if mode == "ranker" else 0
                flow_before = info["mean_flow_m"]
                _, _, terminated, truncated, info = env.step(
                    pcpolicy.spaces.encode_action(proposed[k], env.config.legs))
                steps += 1
                falls += int(info["fell"])
                unreachable += int(info["unreachable"])
                done = terminated or truncated
                log.write(json.dumps({"episode": i, "step": steps - 1, "chosen": k, "n": len(proposed),
                                      "predicted_cm": np.round(5 * scores, 2).tolist(),
                                      "flow_before_cm": round(100 * flow_before, 2),
                                      "flow_after_cm": round(100 * info["mean_flow_m"], 2)}) + "\n")
            outcomes.append(EpisodeOutcome(index=i, object_name=object_label(episode.obj),
                                           success=bool(info["is_success"]), final_flow_m=info["mean_flow_m"],
                                           steps=steps, falls=falls, unreachable=unreachable,
                                           wall_s=time.perf_counter() - started, start_phase_ok=None))
            print(f"episode {i}: success={outcomes[-1].success} flow={info['mean_flow_m']:.3f}", file=sys.stderr,
                  flush=True)
    result = summarise(outcomes, task=task, method=f"ours (candidates by {mode}: {ranker_path})", sim="mujoco",
                       fidelity="full", seed=seed, n_pairs=n_pairs)
    with open(prefix + ".json", "w") as f:
        json.dump(result, f, indent=1)
    env.close()


if __name__ == "__main__":
    main()
