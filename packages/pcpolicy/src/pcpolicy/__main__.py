"""Command line: ``python -m pcpolicy bench --json`` and ``python -m pcpolicy selftest --json``."""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import torch


def _median_ms(fn: Callable[[], Any], repeats: int, warmup: int = 2) -> tuple[float, float]:
    """Median wall-clock and process-CPU milliseconds of ``fn`` (CPU time is what load on a shared
    machine does not inflate, as long as this process runs single-threaded)."""
    for _ in range(warmup):
        fn()
    wall, cpu = [], []
    for _ in range(repeats):
        start_wall, start_cpu = time.perf_counter(), time.process_time()
        fn()
        wall.append((time.perf_counter() - start_wall) * 1000.0)
        cpu.append((time.process_time() - start_cpu) * 1000.0)
    return statistics.median(wall), statistics.median(cpu)


def bench_config(
    scale: str, *, legs: tuple[str, ...], n_points: int, batch_size: int, repeats: int
) -> dict[str, Any]:
    """Time one decision (both legs) and one gradient update at ``batch_size`` for one network scale."""
    from .config import default_config
    from .spaces import Observation
    from .td3 import HybridTD3
    from .testing import PushBoxConfig, make_push_vec_env

    env_config = PushBoxConfig(n_object=n_points, n_background=n_points, legs=legs)
    config = default_config(
        legs=legs,
        scale=scale,
        n_object=n_points,
        n_background=n_points,
        learning_starts=10**9,
        buffer_size=4 * batch_size,
        batch_size=batch_size,
    )
    env = make_push_vec_env(2, env_config, seed=0)
    model = HybridTD3("PointCloudPolicy", env, config, seed=0)
    model.learn(2 * batch_size)  # fill the replay buffer with real transitions (uniform warm-up actions)
    policy = model.to_policy()
    obs = Observation.from_dict({k: v[0] for k, v in env.reset().items()})
    act_ms, act_cpu = _median_ms(lambda: policy.act(obs), repeats)
    model.policy.set_training_mode(True)
    critic_ms, critic_cpu = _median_ms(
        lambda: model.critic_update(model.replay_buffer.sample(batch_size)), repeats
    )
    actor_ms, actor_cpu = _median_ms(
        lambda: model.actor_update(model.replay_buffer.sample(batch_size)), max(3, repeats // 2)
    )
    target_ms, target_cpu = _median_ms(model.target_update, repeats)
    actor_share = config.actor_updates_per_env_step / config.critic_updates_per_env_step
    target_share = config.target_updates_per_env_step / config.critic_updates_per_env_step
    return {
        "act_ms": round(act_ms, 2),
        "update_ms": round(critic_ms + actor_share * actor_ms + target_share * target_ms, 2),
        "act_cpu_ms": round(act_cpu, 2),
        "update_cpu_ms": round(critic_cpu + actor_share * actor_cpu + target_share * target_cpu, 2),
        "critic_update_ms": round(critic_ms, 2),
        "actor_update_ms": round(actor_ms, 2),
        "target_update_ms": round(target_ms, 2),
        "batch_size": batch_size,
        "points": [n_points, n_points],
        "legs": list(legs),
        "config": scale,
        "parameters": int(
            sum(p.numel() for p in model.actor.parameters())
            + sum(p.numel() for p in model.critic.parameters())
        ),
    }


def cmd_bench(args: argparse.Namespace) -> int:
    torch.set_num_threads(args.threads)
    legs = ("FL", "FR")
    result = bench_config(
        "cpu", legs=legs, n_points=args.points, batch_size=args.batch_size, repeats=args.repeats
    )
    result["threads"] = args.threads
    result["load_average_1min"] = round(os.getloadavg()[0], 2)
    result["targets"] = {"act_ms": 20.0, "update_ms": 150.0}
    if not args.skip_paper:
        result["paper"] = bench_config(
            "paper",
            legs=legs,
            n_points=args.points,
            batch_size=args.batch_size,
            repeats=max(3, args.repeats // 4),
        )
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key}: {value}")
    return 0


def cmd_selftest(args: argparse.Namespace) -> int:
    from .selftest import SelftestConfig, run
    from .testing import selftest_env_config

    if args.nice:
        os.nice(args.nice)
    torch.set_num_threads(args.threads)
    config = SelftestConfig(
        env=selftest_env_config(args.points, args.points),
        total_steps=args.steps,
        n_envs=args.n_envs,
        seed=args.seed,
        eval_episodes=args.eval_episodes,
        log_every=args.log_every,
    )
    start = time.perf_counter()
    report = (
        (lambda line: print(f"[{time.perf_counter() - start:6.0f} s] {line}", file=sys.stderr, flush=True))
        if args.log_every
        else None
    )
    result = run(config, report=report)
    model = result.pop("model")
    if args.save:
        model.save_training_state(args.save)
        result["saved"] = str(args.save)
    margin = result["success_rate"] - result["random_location_success_rate"]
    result["passed"] = bool(result["success_rate"] >= 0.8 and margin >= 0.2 and result["wall_s"] <= 900)
    if args.json:
        print(json.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key}: {value}")
    return 0 if result["passed"] else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pcpolicy", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    bench = sub.add_parser("bench", help="time one decision and one gradient update (CPU and paper configs)")
    bench.add_argument("--json", action="store_true")
    bench.add_argument("--threads", type=int, default=1)
    bench.add_argument("--points", type=int, default=400, help="object points = background points")
    bench.add_argument("--batch-size", type=int, default=64)
    bench.add_argument("--repeats", type=int, default=15)
    bench.add_argument("--skip-paper", action="store_true", help="skip the (slow) paper-scale figures")
    bench.set_defaults(func=cmd_bench)
    selftest = sub.add_parser("selftest", help="train HybridTD3 from scratch on PushBoxEnv and evaluate")
    selftest.add_argument("--json", action="store_true")
    selftest.add_argument("--steps", type=int, default=3000)
    selftest.add_argument("--points", type=int, default=64, help="object points = background points")
    selftest.add_argument("--n-envs", type=int, default=4)
    selftest.add_argument("--seed", type=int, default=0)
    selftest.add_argument("--eval-episodes", type=int, default=100)
    selftest.add_argument("--threads", type=int, default=1)
    selftest.add_argument(
        "--nice", type=int, default=10, help="lower this process's priority (shared machine)"
    )
    selftest.add_argument(
        "--log-every", type=int, default=0, help="env steps between progress lines (stderr)"
    )
    selftest.add_argument("--save", type=str, default=None, help="directory for model, buffer and policy.pt")
    selftest.set_defaults(func=cmd_selftest)
    args = parser.parse_args(argv)
    np.set_printoptions(precision=4)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
