"""`legmanip bench --json`: env steps (primitives) per second in proxy and full fidelity, updates per second."""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import torch

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv


def _planning_steps(env: LegManipEnv, n_steps: int, seed: int) -> tuple[float, float, int]:
    """Runs planning-baseline primitives; returns (seconds in step(), seconds in reset(), steps done)."""
    policy = pcpolicy.PlanningPolicy(legs=env.config.legs, motion_scale=env.config.executor.motion_scale_m)
    step_s = reset_s = 0.0
    done, steps, episode = True, 0, 0
    while steps < n_steps:
        if done:
            started = time.perf_counter()
            obs, _ = env.reset(seed=seed + episode)
            reset_s += time.perf_counter() - started
            episode += 1
        action = pcpolicy.spaces.encode_action(policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs)
        started = time.perf_counter()
        obs, _, terminated, truncated, _ = env.step(action)
        step_s += time.perf_counter() - started
        steps += 1
        done = terminated or truncated
    return step_s, reset_s, steps


def bench_env(fidelity: str, sim: str, n_steps: int, seed: int) -> dict:
    """Returns env steps per second (one step = one primitive, object settling included)."""
    env = LegManipEnv(EnvConfig(task="box-push-random", sim=sim, fidelity=fidelity))
    step_s, reset_s, steps = _planning_steps(env, n_steps, seed)
    env.close()
    return {"env_steps_per_s": round(steps / step_s, 3), "s_per_env_step": round(step_s / steps, 3),
            "s_per_reset": round(reset_s / max(1, steps), 3), "steps": steps}


def bench_updates(n_updates: int, seed: int) -> dict:
    """Returns HybridTD3 gradient updates per second (critic, plus the paper's share of actor) at batch 64."""
    from pcpolicy.testing import make_push_vec_env, selftest_env_config

    env = make_push_vec_env(1, selftest_env_config(400, 400), seed=seed)
    model = pcpolicy.HybridTD3("PointCloudPolicy", env, pcpolicy.default_config(learning_starts=64), seed=seed)
    model.learn(80)  # fills the buffer past learning_starts with real transitions
    started = time.perf_counter()
    model.train(gradient_steps=n_updates, batch_size=64)
    seconds = time.perf_counter() - started
    return {"updates_per_s": round(n_updates / seconds, 2), "batch_size": 64, "points": [400, 400],
            "network": model.config.network.name}


def main(argv: list[str] | None = None) -> int:
    """Prints the benchmark JSON."""
    parser = argparse.ArgumentParser(prog="legmanip bench", description=__doc__)
    parser.add_argument("--steps", type=int, default=6, help="primitives per fidelity")
    parser.add_argument("--updates", type=int, default=20)
    parser.add_argument("--sim", default="mujoco", choices=("mujoco", "pybullet"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    result = {
        "proxy": bench_env("proxy", args.sim, args.steps, args.seed),
        "full": bench_env("full", args.sim, args.steps, args.seed),
        "training": bench_updates(args.updates, args.seed),
        "sim": args.sim,
        "machine": {"cpus": os.cpu_count(), "torch_threads": torch.get_num_threads(),
                    "python": platform.python_version()},
    }
    result["full_over_proxy_cost"] = round(result["full"]["s_per_env_step"] / result["proxy"]["s_per_env_step"], 2)
    print(json.dumps(result, indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
