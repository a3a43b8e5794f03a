"""Self-test: train HybridTD3 from scratch on PushBoxEnv, then compare with the random-location baseline."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import torch
from stable_baselines3.common.callbacks import BaseCallback

from .config import HybridTD3Config, default_config
from .policy import Policy, RandomLocationPolicy
from .td3 import HybridTD3
from .testing import PushBoxConfig, evaluate, make_push_vec_env, selftest_env_config


@dataclass(frozen=True, kw_only=True)
class SelftestConfig:
    """What the self-test trains and how it evaluates (sizes chosen to fit 15 min on a shared 2-core CPU)."""

    env: PushBoxConfig = dataclasses.field(default_factory=lambda: selftest_env_config(64, 64))
    total_steps: int = 3000
    n_envs: int = 4
    learning_starts: int = 500
    learning_rate: float = 1e-3  # paper 1e-4 over 50k steps; 3000 steps need faster steps
    tau: float = 0.01
    beta: float | None = None  # None: the paper's temperature for the number of legs
    buffer_size: int = 20_000
    eval_episodes: int = 100
    seed: int = 0
    log_every: int = 500

    def agent_config(self) -> HybridTD3Config:
        """HybridTD3 settings: CPU network, the paper's update rates, this task's sizes."""
        return default_config(
            legs=self.env.legs,
            n_object=self.env.n_object,
            n_background=self.env.n_background,
            learning_starts=self.learning_starts,
            learning_rate=self.learning_rate,
            buffer_size=self.buffer_size,
            tau=self.tau,
            beta=self.beta,
        )


def tiny_selftest_config() -> SelftestConfig:
    """A seconds-scale version for the default test suite."""
    from .testing import tiny_env_config

    return SelftestConfig(
        env=tiny_env_config(), total_steps=600, n_envs=4, learning_starts=200, eval_episodes=40, log_every=0
    )


class _ProgressCallback(BaseCallback):
    def __init__(self, every: int, report: Callable[[str], None], env_config: PushBoxConfig):
        super().__init__()
        self.every = every
        self.report = report
        self.env_config = env_config
        self.next_report = every

    def _on_step(self) -> bool:
        if self.every and self.num_timesteps >= self.next_report:
            self.next_report += self.every
            model: HybridTD3 = self.model  # type: ignore[assignment]
            result = evaluate(model.to_policy(), self.env_config, episodes=30, seed=50_000)
            self.report(
                f"steps {self.num_timesteps} critic updates {model._n_updates} "
                f"eval success {result.success_rate:.2f} final flow {result.mean_final_flow:.3f}"
            )
        return True


def train(config: SelftestConfig, report: Callable[[str], None] | None = None) -> HybridTD3:
    """Train HybridTD3 from scratch on ``config.env`` for ``config.total_steps`` env steps."""
    env = make_push_vec_env(config.n_envs, config.env, seed=config.seed)
    model = HybridTD3("PointCloudPolicy", env, config.agent_config(), seed=config.seed)
    callback = _ProgressCallback(config.log_every, report, config.env) if report else None
    model.learn(config.total_steps, callback=callback)
    return model


def run(config: SelftestConfig | None = None, report: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Train, evaluate the learned policy and the random-location baseline; returns the JSON figures."""
    config = config or SelftestConfig()
    start = time.perf_counter()
    model = train(config, report)
    policy: Policy = model.to_policy()
    learned = evaluate(policy, config.env, episodes=config.eval_episodes, seed=100_000)
    random_location = evaluate(
        RandomLocationPolicy(policy, seed=config.seed),
        config.env,
        episodes=config.eval_episodes,
        seed=100_000,
    )
    return {
        "success_rate": learned.success_rate,
        "random_location_success_rate": random_location.success_rate,
        "steps": int(model.num_timesteps),
        "wall_s": round(time.perf_counter() - start, 1),
        "mean_final_flow": round(learned.mean_final_flow, 4),
        "random_location_mean_final_flow": round(random_location.mean_final_flow, 4),
        "critic_updates": int(model._n_updates),
        "actor_updates": int(model._n_actor_updates),
        "eval_episodes": config.eval_episodes,
        "points": [config.env.n_object, config.env.n_background],
        "threads": torch.get_num_threads(),
        "model": model,
    }
