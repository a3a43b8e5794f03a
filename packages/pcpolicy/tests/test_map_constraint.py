"""Map constraints: HybridTD3 and Policy choose only allowed pairs and act, explore and learn with the constrained
motions; a malformed constraint raises."""

import numpy as np
import pytest
import torch

from pcpolicy import ChainedMapConstraint, HybridTD3, Policy, chain_map_constraints, default_config
from pcpolicy.maps import apply_map_constraint
from pcpolicy.spaces import OBJECT_POINTS
from pcpolicy.td3 import critic_target_values
from pcpolicy.testing import PushBoxEnv, make_push_vec_env, tiny_env_config


class FirstHalfLevel:
    """Allows only the first half of the object points (every leg) and removes the motions' vertical part."""

    def __init__(self):
        self.calls = 0

    def __call__(self, observations, motion):
        self.calls += 1
        n_object = observations[OBJECT_POINTS].shape[1]
        allowed = torch.zeros(motion.shape[:-1], dtype=torch.bool)
        allowed[:, : n_object // 2] = True
        return motion * motion.new_tensor([1.0, 1.0, 0.0]), allowed


def _tiny_model(n_envs=2, **overrides):
    env_config = tiny_env_config()
    config = default_config(legs=env_config.legs, n_object=env_config.n_object, n_background=env_config.n_background,
                            **{"learning_starts": 20, "buffer_size": 500, "batch_size": 16, **overrides})
    env = make_push_vec_env(n_envs, env_config, seed=0)
    return HybridTD3("PointCloudPolicy", env, config, seed=0), env


@pytest.mark.parametrize("epsilon", [0.0, 1.0])
def test_exploring_chooses_allowed_pairs_and_keeps_the_motion_level(epsilon):
    model, env = _tiny_model(n_envs=2, epsilon=epsilon, exploration_noise=0.3)
    model.map_constraint = FirstHalfLevel()
    model._last_obs, model._last_obs_indices = env.reset(), None
    model.num_timesteps = 100
    vectors = np.concatenate([model._sample_action(20, n_envs=2)[0] for _ in range(60)])
    n_object = model.config.n_object
    assert np.all(vectors[:, 0] < n_object // 2)
    assert len(np.unique(vectors[:, 0])) > 3  # still exploring among the allowed points
    np.testing.assert_array_equal(vectors[:, 4], 0.0)  # the noise did not put a vertical part back
    assert np.abs(vectors[:, 2:4]).max() > 0.0


def test_policy_acts_under_the_constraint_it_was_trained_with():
    model, env = _tiny_model(n_envs=1)
    constraint = FirstHalfLevel()
    model.map_constraint = constraint
    policy = model.to_policy()
    assert policy.map_constraint is constraint
    observation, _ = PushBoxEnv(tiny_env_config(), seed=3).reset(seed=3)
    scores, motions = policy.maps(observation)
    half = model.config.n_object // 2
    assert np.all(np.isneginf(scores[half:])) and np.all(np.isfinite(scores[:half]))
    np.testing.assert_array_equal(motions[..., 2], 0.0)
    assert policy.act(observation).point_index < half
    free = Policy.from_networks(model.config, model.actor, model.critic)  # no constraint: the same networks' maps
    free_scores, free_motions = free.maps(observation)
    np.testing.assert_allclose(free_motions[..., :2], motions[..., :2])
    assert np.all(np.isfinite(free_scores))


def test_td_target_is_the_expectation_over_allowed_pairs_only():
    next_q = torch.tensor([[[-1.0], [-2.0], [-50.0]]])  # (1, 3 points, 1 leg)
    allowed = torch.tensor([[[True], [True], [False]]])
    rewards, dones = torch.zeros(1), torch.zeros(1)
    target = critic_target_values(rewards, dones, next_q, next_q, beta=1.0, gamma=1.0, q_clamp=(-100.0, 0.0),
                                  allowed=allowed)
    weights = torch.softmax(torch.tensor([-1.0, -2.0]), dim=0)
    assert float(target) == pytest.approx(float(weights @ torch.tensor([-1.0, -2.0])), rel=1e-6)
    uniform = critic_target_values(rewards, dones, next_q, next_q, beta=1.0, gamma=1.0, q_clamp=(-100.0, 0.0),
                                   uniform_location=True, allowed=allowed)
    assert float(uniform) == pytest.approx(-1.5)


def test_updates_apply_the_constraint_to_the_target_and_the_actor_loss():
    model, _ = _tiny_model(n_envs=1, learning_starts=1000)
    model.learn(24)
    constraint = FirstHalfLevel()
    model.map_constraint = constraint
    data = model.replay_buffer.sample(16)
    critic_loss = model.critic_update(data)
    assert constraint.calls == 1  # the TD target's next-state map
    actor_loss = model.actor_update(data)
    assert constraint.calls == 2 and np.isfinite(critic_loss) and np.isfinite(actor_loss)
    grads = [p.grad for p in model.actor.parameters() if p.grad is not None]
    assert grads and all(torch.isfinite(g).all() for g in grads)


@pytest.mark.parametrize("bad, message", [
    (lambda obs, motion: (motion[..., :2], torch.ones(motion.shape[:-1], dtype=torch.bool)), "motion map of shape"),
    (lambda obs, motion: (motion, torch.ones(motion.shape[:-1])), "bool mask"),
    (lambda obs, motion: (motion * float("nan"), torch.ones(motion.shape[:-1], dtype=torch.bool)), "not finite"),
    (lambda obs, motion: (motion, torch.zeros(motion.shape[:-1], dtype=torch.bool)), "allowed no"),
])
def test_a_malformed_constraint_raises_naming_the_problem(bad, message):
    motion = torch.zeros(2, 8, 2, 3)
    observations = {OBJECT_POINTS: torch.zeros(2, 8, 3)}
    with pytest.raises(ValueError, match=message):
        apply_map_constraint(bad, observations, motion)


class FirstPointsOnly:
    """Allows only the first `n` object points (every leg); motions unchanged."""

    def __init__(self, n):
        self.n = n

    def __call__(self, observations, motion):
        allowed = torch.zeros(motion.shape[:-1], dtype=torch.bool)
        allowed[:, : self.n] = True
        return motion, allowed


class LastPointOnly:
    """Allows only the last object point (every leg); motions unchanged."""

    def __call__(self, observations, motion):
        allowed = torch.zeros(motion.shape[:-1], dtype=torch.bool)
        allowed[:, -1] = True
        return motion, allowed


def _raw_batch(batch=2, n_object=8, n_legs=2):
    observations = {OBJECT_POINTS: torch.rand(batch, n_object, 3)}
    return observations, torch.rand(batch, n_object, n_legs, 3) * 2.0 - 1.0


def test_chained_constraints_pass_motions_on_and_narrow_the_allowed_pairs():
    observations, motion = _raw_batch()
    chained = chain_map_constraints(FirstHalfLevel(), FirstPointsOnly(2))
    constrained, allowed = apply_map_constraint(chained, observations, motion)
    np.testing.assert_array_equal(constrained[..., 2].numpy(), 0.0)  # the first one's level motions reach the end
    assert allowed[:, :2].all() and not allowed[:, 2:].any()
    assert chained.narrowing_skipped == [0, 0]


def test_a_chained_constraint_that_would_leave_nothing_is_skipped_for_that_observation():
    observations, motion = _raw_batch()
    chained = chain_map_constraints(FirstPointsOnly(2), LastPointOnly())
    _, allowed = apply_map_constraint(chained, observations, motion)
    assert allowed[:, :2].all() and not allowed[:, 2:].any()  # the first one's pairs kept
    assert chained.narrowing_skipped == [0, 2]


def test_chain_of_one_or_none_and_bad_members():
    only = FirstPointsOnly(2)
    assert chain_map_constraints(None, only, None) is only
    assert chain_map_constraints(None) is None
    with pytest.raises(TypeError, match="callable"):
        ChainedMapConstraint(only, "not a constraint")
    with pytest.raises(ValueError, match="at least one"):
        ChainedMapConstraint()
    observations, motion = _raw_batch()
    with pytest.raises(ValueError, match="bool mask"):  # a malformed member is named as apply_map_constraint names it
        ChainedMapConstraint(only, lambda obs, m: (m, torch.ones(3)))(observations, motion)
