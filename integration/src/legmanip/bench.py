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
from legmanip.executor import ExecutorConfig


def _planning_steps(env: LegManipEnv, n_steps: int, seed: int) -> tuple[float, float, int]:
    """Runs planning-baseline primitives; returns (seconds in step(), seconds in reset(), steps done)."""
    policy = pcpolicy.PlanningPolicy(legs=env.config.legs, motion_scale=env.executor_config.motion_scale_m)
    step_s = reset_s = step_cpu_s = 0.0
    done, steps, episode = True, 0, 0
    while steps < n_steps:
        if done:
            started = time.perf_counter()
            obs, _ = env.reset(seed=seed + episode)
            reset_s += time.perf_counter() - started
            episode += 1
        action = pcpolicy.spaces.encode_action(policy.act(pcpolicy.Observation.from_dict(obs)), env.config.legs)
        started, cpu_started = time.perf_counter(), time.process_time()
        obs, _, terminated, truncated, _ = env.step(action)
        step_s += time.perf_counter() - started
        step_cpu_s += time.process_time() - cpu_started
        steps += 1
        done = terminated or truncated
    return step_s, step_cpu_s, reset_s, steps


def bench_env(fidelity: str, sim: str, n_steps: int, seed: int, proxy_dt: float = 0.001) -> dict:
    """Returns env steps per second (one step = one primitive, object settling included).

    Wall-clock and process CPU time are both given: on a shared machine the CPU figure is the stable one.
    """
    env = LegManipEnv(EnvConfig(task="box-push-random", sim=sim, fidelity=fidelity,
                                executor=ExecutorConfig(proxy_dt=proxy_dt)))
    step_s, step_cpu_s, reset_s, steps = _planning_steps(env, n_steps, seed)
    env.close()
    return {"env_steps_per_s": round(steps / step_s, 3), "s_per_env_step": round(step_s / steps, 3),
            "cpu_s_per_env_step": round(step_cpu_s / steps, 3), "cpu_env_steps_per_s": round(steps / step_cpu_s, 3),
            "s_per_reset": round(reset_s / max(1, steps), 3), "steps": steps}


def bench_updates(n_updates: int, seed: int) -> dict:
    """Returns HybridTD3 gradient updates per second (critic, plus the paper's share of actor) at batch 64."""
    from pcpolicy.testing import make_push_vec_env, selftest_env_config

    torch.set_num_threads(1)  # as in training: one thread per process, one process per core
    env = make_push_vec_env(1, selftest_env_config(400, 400), seed=seed)
    model = pcpolicy.HybridTD3("PointCloudPolicy", env, pcpolicy.default_config(learning_starts=64), seed=seed)
    model.learn(80)  # fills the buffer past learning_starts with real transitions
    critic_before = model._n_updates
    started, cpu_started = time.perf_counter(), time.process_time()
    model.train(gradient_steps=n_updates, batch_size=64)  # env steps' worth of updates at the paper's rates
    seconds, cpu_seconds = time.perf_counter() - started, time.process_time() - cpu_started
    critic_updates = model._n_updates - critic_before
    return {"env_steps_of_updates_per_s": round(n_updates / seconds, 3),
            "critic_updates_per_s": round(critic_updates / seconds, 2),
            "cpu_critic_updates_per_s": round(critic_updates / cpu_seconds, 2),
            "critic_updates": int(critic_updates), "batch_size": 64, "points": [400, 400],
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
        "proxy_2ms": bench_env("proxy", args.sim, args.steps, args.seed, proxy_dt=0.002),
        "full": bench_env("full", args.sim, args.steps, args.seed),
        "training": bench_updates(args.updates, args.seed),
        "sim": args.sim,
        "machine": {"cpus": os.cpu_count(), "torch_threads": torch.get_num_threads(),
                    "python": platform.python_version()},
    }
    result["full_over_proxy_cpu_cost"] = round(
        result["full"]["cpu_s_per_env_step"] / result["proxy"]["cpu_s_per_env_step"], 2)
    print(json.dumps(result, indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
