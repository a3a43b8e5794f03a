"""How much of the lookahead's gain survives a millimetre: each candidate of lookahead.py, run on an exact copy of
the env (nominal) and on copies with the object moved by a small rigid offset (PERTURB_M along a random horizontal
direction, turned by PERTURB_DEG about the vertical), as a perception error of that size would leave it.

If choosing by the nominal outcome still wins in the perturbed worlds, the outcome is a property of the state a
ranker could learn; if not, the lookahead's gain is luck no observation-based choice can reproduce.

The episodes advance by the policy's own pick (the bundled policy as eval acts), so the states are the policy's.
  python results/2026-12-24-s34/oracle/predictability.py TASK EPISODES SEED OUT.jsonl [N_WORLDS] [PERTURB_M] [PERTURB_DEG]
"""

import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import pcpolicy  # noqa: E402
from lookahead import candidates, snapshot  # noqa: E402
from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import (acting_stack, bundled_acting_settings, bundled_checkpoint, make_policy,  # noqa: E402
                               object_label, reset_to_episode)
from legmanip.tasks import episodes as episodes_of  # noqa: E402


def perturbed(env: LegManipEnv, rng: np.random.Generator, shift_m: float, turn_deg: float) -> LegManipEnv:
    twin = snapshot(env)
    sim, name = twin.scene.sim, twin.scene.object_name
    pose = sim.object_pose(name).copy()
    heading = rng.uniform(0, 2 * np.pi)
    angle = np.radians(turn_deg) * rng.choice([-1.0, 1.0])
    c, s = np.cos(angle), np.sin(angle)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    pose[:3, :3] = turn @ pose[:3, :3]
    pose[:2, 3] += shift_m * np.array([np.cos(heading), np.sin(heading)])
    sim.set_object_pose(name, pose)
    return twin


def main():
    task, n, seed, out = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    n_worlds = int(sys.argv[5]) if len(sys.argv) > 5 else 2
    shift_m = float(sys.argv[6]) if len(sys.argv) > 6 else 0.002
    turn_deg = float(sys.argv[7]) if len(sys.argv) > 7 else 1.0
    rng = np.random.default_rng(seed)
    checkpoint = bundled_checkpoint(task, "ours")
    executor_settings, tip_shield = bundled_acting_settings(checkpoint)
    overrides = (("object_split", "test"),) if task.startswith("multi") else ()
    env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), task_overrides=overrides,
                                executor_overrides=executor_settings))
    policy = make_policy("ours", task, checkpoint, seed, env.executor_config.motion_scale_m)
    stack = acting_stack(policy, "ours", env, tip_shield=tip_shield, reach_filter=True)
    proposer = stack.policy.policy
    drawn = episodes_of(env.task, n, seed, object_names=env._object_names())
    with open(out, "w") as log:
        for i in range(n):
            _, info, episode = reset_to_episode(env, seed, i, drawn)
            done = info["is_success"] or info["fell"]
            step = 0
            while not done:
                proposed = candidates(env, proposer, 6)
                flow_before = info["mean_flow_m"]
                if len(proposed) > 1:
                    worlds = []
                    for w in range(n_worlds + 1):
                        flows = []
                        for action in proposed:
                            twin = snapshot(env) if w == 0 else perturbed(env, rng, shift_m, turn_deg)
                            _, _, _, _, twin_info = twin.step(pcpolicy.spaces.encode_action(action, env.config.legs))
                            flows.append(round(100 * twin_info["mean_flow_m"], 2))
                        worlds.append(flows)
                    log.write(json.dumps({"episode": i, "object": object_label(episode.obj), "step": step,
                                          "flow_before_cm": round(100 * flow_before, 2),
                                          "nominal_cm": worlds[0], "perturbed_cm": worlds[1:]}) + "\n")
                    log.flush()
                _, _, terminated, truncated, info = env.step(
                    pcpolicy.spaces.encode_action(proposed[0], env.config.legs))
                done = terminated or truncated
                step += 1
            print(f"episode {i} done", file=sys.stderr, flush=True)
    env.close()


if __name__ == "__main__":
    main()
