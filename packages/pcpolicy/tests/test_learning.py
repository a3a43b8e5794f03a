import dataclasses

import pytest
import torch

from pcpolicy import Policy
from pcpolicy.selftest import SelftestConfig, run, train
from pcpolicy.testing import evaluate, tiny_env_config


def test_success_rises_on_tiny_push_task():
    """From scratch, about a thousand env steps: the greedy policy learns to push the box toward its goal.

    At 700 steps seed 0 reached 0.125 on one machine and above 0.2 on another (results/2026-12-17-s18/tiny-learning):
    1200 steps reach 0.75 here."""
    torch.set_num_threads(1)
    env = dataclasses.replace(tiny_env_config(), max_steps=1)
    config = SelftestConfig(
        env=env, total_steps=1200, learning_starts=300, n_envs=4, learning_rate=1e-3, log_every=0
    )
    untrained = evaluate(Policy.create(config.agent_config(), seed=0), env, episodes=40, seed=100_000)
    model = train(config)
    trained = evaluate(model.to_policy(), env, episodes=40, seed=100_000)
    assert untrained.success_rate <= 0.05
    assert trained.success_rate >= untrained.success_rate + 0.2
    assert trained.mean_final_flow < 0.75 * untrained.mean_final_flow


@pytest.mark.slow
def test_full_selftest_meets_its_targets():
    """`python -m pcpolicy selftest`: >= 80 % success, >= 20 points over random location, <= 15 min."""
    torch.set_num_threads(1)
    result = run(SelftestConfig())
    assert result["success_rate"] >= 0.8
    assert result["success_rate"] - result["random_location_success_rate"] >= 0.2
    assert result["wall_s"] <= 900
