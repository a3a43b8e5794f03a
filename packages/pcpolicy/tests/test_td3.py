import dataclasses
import tempfile

import numpy as np
import pytest
import torch

from pcpolicy import HybridTD3, default_config
from pcpolicy import spaces as pcpolicy_spaces
from pcpolicy.td3 import critic_target_values
from pcpolicy.testing import PushBoxEnv, make_push_vec_env, tiny_env_config


def _tiny_model(n_envs=2, env_config=None, **overrides):
    env_config = env_config or tiny_env_config()
    config = default_config(
        legs=env_config.legs,
        n_object=env_config.n_object,
        n_background=env_config.n_background,
        **{"learning_starts": 20, "buffer_size": 500, "batch_size": 16, **overrides},
    )
    env = make_push_vec_env(n_envs, env_config, seed=0)
    return HybridTD3("PointCloudPolicy", env, config, seed=0), env


def test_target_is_clamped_to_paper_range():
    q = torch.zeros(3, 4, 2)
    rewards = torch.tensor([-30.0, 5.0, -1.0])
    dones = torch.tensor([1.0, 1.0, 1.0])
    target = critic_target_values(rewards, dones, q, q, beta=0.1, gamma=0.99, q_clamp=(-20.0, 0.0))
    torch.testing.assert_close(target, torch.tensor([-20.0, 0.0, -1.0]))
    very_low = torch.full((1, 4, 2), -1000.0)
    target = critic_target_values(
        torch.tensor([-1.0]),
        torch.tensor([0.0]),
        very_low,
        very_low,
        beta=0.1,
        gamma=0.99,
        q_clamp=(-20.0, 0.0),
    )
    torch.testing.assert_close(target, torch.tensor([-20.0]))


def test_target_is_softmax_expectation_of_twin_minimum():
    q1 = torch.tensor([[[-1.0], [-2.0], [-3.0]]])
    q2 = torch.tensor([[[-1.5], [-1.0], [-4.0]]])
    minimum = torch.tensor([-1.5, -2.0, -4.0])
    for beta in (0.05, 1.0, 100.0):
        weights = torch.softmax(minimum / beta, dim=0)
        expected = -0.5 + 0.99 * (weights * minimum).sum()
        target = critic_target_values(
            torch.tensor([-0.5]), torch.tensor([0.0]), q1, q2, beta=beta, gamma=0.99, q_clamp=(-20.0, 0.0)
        )
        torch.testing.assert_close(target, expected.reshape(1))
    # Small β: close to the max of the minimum map; large β: close to its mean.
    sharp = critic_target_values(
        torch.zeros(1), torch.zeros(1), q1, q2, beta=1e-3, gamma=1.0, q_clamp=(-20, 0)
    )
    flat = critic_target_values(torch.zeros(1), torch.zeros(1), q1, q2, beta=1e3, gamma=1.0, q_clamp=(-20, 0))
    assert sharp.item() == pytest.approx(-1.5, abs=1e-3)
    assert flat.item() == pytest.approx(minimum.mean().item(), abs=1e-2)


def test_beta_defaults_follow_leg_count():
    assert default_config(("FL",)).location_temperature == 0.1
    assert default_config(("FL", "FR")).location_temperature == 0.05
    assert default_config(("FL",), beta=0.3).location_temperature == 0.3


def test_space_mismatch_is_rejected():
    env = make_push_vec_env(1, tiny_env_config(), seed=0)
    with pytest.raises(ValueError, match="shape"):
        HybridTD3("PointCloudPolicy", env, default_config(n_object=400, n_background=400))
    with pytest.raises(ValueError, match="action space"):
        HybridTD3("PointCloudPolicy", env, default_config(legs=("FL", "FR"), n_object=32, n_background=32))


def test_warmup_uniform_then_policy_with_noise_batched():
    model, env = _tiny_model(n_envs=3, learning_starts=10_000, epsilon=0.0, exploration_noise=0.2, beta=1e-7)
    model._last_obs = env.reset()
    model._last_obs_indices = None
    warm = np.concatenate([model._sample_action(10_000, n_envs=3)[0] for _ in range(100)])
    assert warm.shape == (300, 5)
    assert len(np.unique(warm[:, 0])) > 25  # locations uniform over the 32 object points
    assert abs(warm[:, 2:].mean()) < 0.1 and warm[:, 2:].std() == pytest.approx(1 / np.sqrt(3), abs=0.05)
    model.num_timesteps = 10_000  # past warm-up: softmax location (β tiny -> argmax), noisy motion
    greedy, _ = model.predict(model._last_obs, deterministic=True)
    samples = np.stack([model._sample_action(10_000, n_envs=3)[0] for _ in range(50)])  # (50, 3, 5)
    assert np.all(samples[:, :, 0] == greedy[None, :, 0])
    noise = samples[:, :, 2:] - greedy[None, :, 2:]
    assert 0.1 < noise.std() < 0.25  # clipping at +-1 only shrinks it


def test_epsilon_explores_uniformly():
    model, env = _tiny_model(n_envs=1, epsilon=1.0, exploration_noise=0.0)
    model._last_obs = env.reset()
    model._last_obs_indices = None
    model.num_timesteps = 100
    points = [model._sample_action(20, n_envs=1)[0][0, 0] for _ in range(200)]
    assert len(np.unique(points)) > 20


def test_replay_buffer_holds_indices_point_leg_and_terminal_observations():
    env_config = dataclasses.replace(tiny_env_config(), max_steps=1, rotation_gain=0.0)
    model, env = _tiny_model(n_envs=2, env_config=env_config, learning_starts=1000)
    model.learn(40)
    buffer = model.replay_buffer
    n = buffer.pos
    assert n == 20
    actions = buffer.actions[:n]
    np.testing.assert_array_equal(actions[..., :2], np.rint(actions[..., :2]))  # point index and leg stored
    for t in (0, 7, 19):
        obs = {k: v[t] for k, v in buffer.observations.items()}
        next_obs = {k: v[t] for k, v in buffer.next_observations.items()}
        recomputed, recomputed_next = model.compute_indices(obs), model.compute_indices(next_obs)
        for name in buffer.index_shapes:
            np.testing.assert_allclose(buffer.indices[name][t], recomputed[name], atol=1e-6)
            np.testing.assert_allclose(buffer.next_indices[name][t], recomputed_next[name], atol=1e-6)
        # Every step ends its episode: next_obs is the terminal observation, not the next episode's start.
        assert not np.allclose(next_obs["object_points"], buffer.observations["object_points"][t + 1])
        flow = np.linalg.norm(next_obs["goal_flow"], axis=-1).mean(axis=-1)
        np.testing.assert_allclose(-flow, buffer.rewards[t], atol=1e-5)
    assert np.all(buffer.dones[:n] == 1.0)
    # Truncated (time limit) transitions are bootstrapped; only real successes terminate.
    success = -buffer.rewards[:n] < env_config.success_threshold
    np.testing.assert_array_equal(buffer.timeouts[:n] == 0.0, success)


def test_update_rates_per_env_step():
    model, _ = _tiny_model(n_envs=2, learning_starts=20, batch_size=8)
    model.learn(30)
    trained_env_steps = 30 - 20  # trains after each rollout that ends past learning_starts
    assert model._n_updates == 2 * trained_env_steps
    assert model._n_actor_updates == trained_env_steps // 2
    assert model._n_target_updates == trained_env_steps // 2
    custom, _ = _tiny_model(
        n_envs=2,
        learning_starts=20,
        batch_size=8,
        critic_updates_per_env_step=1.0,
        actor_updates_per_env_step=1.0,
        target_updates_per_env_step=0.25,
    )
    custom.learn(30)
    assert (custom._n_updates, custom._n_actor_updates, custom._n_target_updates) == (10, 10, 2)


def test_critic_update_changes_only_critic_and_actor_update_only_actor():
    model, _ = _tiny_model(n_envs=2, learning_starts=20)
    model.learn(24)
    data = model.replay_buffer.sample(16)
    actor_before = [p.detach().clone() for p in model.actor.parameters()]
    critic_before = [p.detach().clone() for p in model.critic.parameters()]
    model.critic_update(data)
    assert all(torch.equal(a, b) for a, b in zip(actor_before, model.actor.parameters(), strict=False))
    assert any(not torch.equal(a, b) for a, b in zip(critic_before, model.critic.parameters(), strict=False))
    critic_mid = [p.detach().clone() for p in model.critic.parameters()]
    model.actor_update(data)
    assert all(torch.equal(a, b) for a, b in zip(critic_mid, model.critic.parameters(), strict=False))
    assert any(not torch.equal(a, b) for a, b in zip(actor_before, model.actor.parameters(), strict=False))


def test_env_raises_on_nan_observation():
    model, env = _tiny_model(n_envs=1)
    obs = env.reset()
    obs["goal_flow"][0, 0, 0] = np.nan
    with pytest.raises(ValueError, match="goal_flow contains NaN"):
        model.predict(obs)


def test_single_observation_predict():
    model, _ = _tiny_model(n_envs=1)
    obs, _ = PushBoxEnv(tiny_env_config(), seed=3).reset(seed=3)
    vector, _ = model.predict(obs, deterministic=True)
    assert vector.shape == (5,)
    assert model.action_space.contains(vector)


def test_leg_selection_trains_and_stores_both_legs():
    env_config = dataclasses.replace(tiny_env_config(), legs=("FL", "FR"))
    model, env = _tiny_model(n_envs=2, env_config=env_config, learning_starts=20, batch_size=8)
    assert model.beta == 0.05
    model.learn(30)
    legs_used = np.unique(model.replay_buffer.actions[: model.replay_buffer.pos, :, 1])
    np.testing.assert_array_equal(legs_used, [0.0, 1.0])
    vectors, _ = model.predict(env.reset(), deterministic=True)
    assert vectors.shape == (2, 5) and set(vectors[:, 1]) <= {0.0, 1.0}


def test_flow_baseline_training_uses_flow_motion_and_no_actor():
    model, env = _tiny_model(
        n_envs=2, learning_starts=20, batch_size=8, motion_policy="flow", flow_motion_scale=0.12
    )
    actor_before = [p.detach().clone() for p in model.actor.parameters()]
    model.learn(30)
    buffer = model.replay_buffer
    for t in (0, 5, 14):  # warm-up and learned steps alike: the motion is the flow at the chosen point
        for e in range(2):
            point = int(buffer.actions[t, e, 0])
            expected = np.clip(buffer.observations["goal_flow"][t, e, point] / 0.12, -1, 1)
            np.testing.assert_allclose(buffer.actions[t, e, 2:], expected, atol=1e-6)
    assert all(torch.equal(a, b) for a, b in zip(actor_before, model.actor.parameters(), strict=True))
    assert model._n_updates == 20
    policy = model.to_policy()
    obs = {k: v[0] for k, v in env.reset().items()}
    action = policy.act(obs)
    np.testing.assert_allclose(
        action.motion, np.clip(obs["goal_flow"][action.point_index] / 0.12, -1, 1), atol=1e-6
    )


def test_random_location_baseline_training_keeps_locations_uniform():
    model, env = _tiny_model(
        n_envs=2, learning_starts=10, batch_size=8, location_policy="random", epsilon=0.0
    )
    model.learn(60)
    points = model.replay_buffer.actions[5:30, :, 0].ravel()  # all after warm-up
    assert len(np.unique(points)) > 20
    target = critic_target_values(
        torch.zeros(1),
        torch.zeros(1),
        torch.tensor([[[-1.0], [-3.0]]]),
        torch.tensor([[[-1.0], [-3.0]]]),
        beta=0.1,
        gamma=1.0,
        q_clamp=(-20, 0),
        uniform_location=True,
    )
    assert target.item() == pytest.approx(-2.0)
    policy = model.to_policy()
    obs = {k: v[0] for k, v in env.reset().items()}
    assert len({policy.act(obs).point_index for _ in range(30)}) > 10
    with pytest.raises(ValueError, match="location_policy"):
        default_config(location_policy="nearest")


def test_init_from_policy_copies_networks_and_refuses_mismatches():
    trained, env = _tiny_model(n_envs=1)
    trained.learn(60)
    policy = trained.to_policy()
    fresh, fresh_env = _tiny_model(n_envs=1)
    obs = fresh_env.reset()
    before, _ = fresh.predict(obs, deterministic=True)
    fresh.init_from_policy(policy)
    after, _ = fresh.predict(obs, deterministic=True)
    expected, _ = trained.predict(obs, deterministic=True)
    np.testing.assert_allclose(after, expected, atol=1e-6)
    assert not np.allclose(before, after)  # the fresh networks acted otherwise
    for online, target in ((fresh.actor, fresh.actor_target), (fresh.critic, fresh.critic_target)):
        for a, b in zip(online.parameters(), target.parameters(), strict=True):
            torch.testing.assert_close(a, b)
            assert a.data_ptr() != b.data_ptr()  # targets are copies, not shared tensors
    assert fresh.num_timesteps == 0  # counters stay fresh

    two_legs = dataclasses.replace(tiny_env_config(), legs=("FL", "FR"))
    other, _ = _tiny_model(n_envs=1, env_config=two_legs)
    with pytest.raises(ValueError, match="legs"):
        other.init_from_policy(policy)



@pytest.mark.parametrize("kept_leg", ["FL", "FR"])
def test_init_from_policy_keeps_one_leg_of_a_two_leg_policy(kept_leg):
    two_legs = dataclasses.replace(tiny_env_config(), legs=("FL", "FR"))
    trained, env = _tiny_model(n_envs=1, env_config=two_legs)
    trained.learn(40)
    source = trained.to_policy()
    one_leg = dataclasses.replace(tiny_env_config(), legs=(kept_leg,))
    fresh, _ = _tiny_model(n_envs=1, env_config=one_leg)
    fresh.init_from_policy(source)
    derived = fresh.to_policy()
    assert derived.legs == (kept_leg,)

    batch = env.reset()
    observation = {key: value[0] for key, value in batch.items()}
    column = source.legs.index(kept_leg)
    np.testing.assert_allclose(derived.critic_map(observation)[:, 0], source.critic_map(observation)[:, column],
                               atol=1e-5)
    np.testing.assert_allclose(derived.actor_map(observation)[:, 0], source.actor_map(observation)[:, column],
                               atol=1e-6)
    for online, target in ((fresh.actor, fresh.actor_target), (fresh.critic, fresh.critic_target)):
        for a, b in zip(online.parameters(), target.parameters(), strict=True):
            torch.testing.assert_close(a, b)
            assert a.data_ptr() != b.data_ptr()


def test_leg_subset_state_refuses_legs_out_of_range():
    from pcpolicy.maps import leg_subset_state

    model, _ = _tiny_model(n_envs=1)
    with pytest.raises(ValueError, match="leg indices"):
        leg_subset_state(model.actor, [1])
    with pytest.raises(ValueError, match="leg indices"):
        leg_subset_state(model.critic, [])


def test_behaviour_prior_acts_in_its_fraction_of_rollout_steps_warmup_included():
    from pcpolicy import PlanningPolicy

    model, env = _tiny_model(n_envs=2, learning_starts=10_000, exploration_noise=0.0)
    prior = PlanningPolicy(legs=model.config.legs)
    model._last_obs = env.reset()
    model._last_obs_indices = None
    expected = [pcpolicy_spaces.encode_action(prior.act(pcpolicy_spaces.Observation.from_dict(
        {k: v[i] for k, v in model._last_obs.items()})), model.config.legs) for i in range(2)]
    model.behaviour_prior, model.prior_fraction = prior, 1.0
    for timesteps in (0, 10_000):  # in warm-up and after it
        model.num_timesteps = timesteps
        vectors = model._sample_action(10_000, n_envs=2)[0]
        np.testing.assert_allclose(vectors, np.stack(expected))
    model.prior_fraction = 0.3
    model.prior_actions = 0
    for _ in range(200):
        model._sample_action(10_000, n_envs=2)
    assert 0.2 < model.prior_actions / 400 < 0.4
    model.prior_fraction = 1.5
    with pytest.raises(ValueError, match="prior_fraction"):
        model._sample_action(10_000, n_envs=2)


def test_behaviour_prior_transitions_land_in_the_replay_buffer_with_noisy_motion():
    from pcpolicy import PlanningPolicy

    model, env = _tiny_model(n_envs=1, learning_starts=1000, exploration_noise=0.2)
    model.behaviour_prior, model.prior_fraction = PlanningPolicy(legs=model.config.legs), 1.0
    model.learn(12)
    actions = model.replay_buffer.actions[: model.replay_buffer.pos, 0]
    observations = model.replay_buffer.observations
    planned = np.stack([pcpolicy_spaces.encode_action(model.behaviour_prior.act(pcpolicy_spaces.Observation.from_dict(
        {k: v[t, 0] for k, v in observations.items()})), model.config.legs) for t in range(len(actions))])
    np.testing.assert_array_equal(actions[:, :2], planned[:, :2])  # the prior's point and leg
    assert 0.0 < np.abs(actions[:, 2:] - planned[:, 2:]).mean() < 0.3  # its motion, with the rollout's noise
    assert model.prior_actions == 12


def test_replay_buffer_marks_the_prior_transitions():
    from pcpolicy import PlanningPolicy

    model, _ = _tiny_model(n_envs=2, learning_starts=1000)
    model.behaviour_prior, model.prior_fraction = PlanningPolicy(legs=model.config.legs), 0.5
    model.learn(40)
    marked = model.replay_buffer.from_prior[: model.replay_buffer.pos]
    assert marked.sum() == model.prior_actions and 0 < model.prior_actions < 40
    batch = model.replay_buffer.sample(64)
    assert set(batch.from_prior.unique().tolist()) <= {0.0, 1.0}


def test_prior_bc_weight_pulls_the_actor_toward_the_prior_motions():
    """With the behaviour-cloning term on, actor updates bring the actor's motion at the prior's points closer to
    the prior's motions; without it they do not have to; a bad weight is refused."""
    from pcpolicy import PlanningPolicy
    from pcpolicy.maps import prepare_inputs

    def bc_distance(model, data):
        with torch.no_grad():
            motion = model.actor(prepare_inputs(data.observations, model.config.network.flow_scale), data.indices)
            return float(model._prior_bc_loss(motion, data))

    model, _ = _tiny_model(n_envs=1, learning_starts=1000, exploration_noise=0.0, learning_rate=1e-3)
    model.behaviour_prior, model.prior_fraction = PlanningPolicy(legs=model.config.legs), 1.0
    model.learn(24)
    torch.manual_seed(0)
    data = model.replay_buffer.sample(24)
    model.prior_bc_weight = 1.0
    before = bc_distance(model, data)
    for _ in range(40):
        model.actor_update(data)
    assert bc_distance(model, data) < 0.5 * before
    assert model._bc_losses and np.isfinite(model._bc_losses).all()
    model.prior_bc_weight = float("nan")
    with pytest.raises(ValueError, match="prior_bc_weight"):
        model.actor_update(data)
    model.prior_bc_weight = 0.0  # off: no term
    assert model._prior_bc_loss(torch.zeros(24, model.config.n_object, 1, 3), data) is None


def test_prior_margin_makes_the_critic_rank_the_prior_locations_first():
    """DQfD's large-margin term: critic updates with it bring the prior's (point, leg) to the top of Q1's map on
    the prior's transitions; the loss is never negative; a bad setting is refused."""
    from pcpolicy import PlanningPolicy
    from pcpolicy.maps import prepare_inputs

    def prior_ranked_first(model, data):
        """Share of the batch where Q1 of the prior's action beats Q1 of every other location at the actor's motion."""
        with torch.no_grad():
            motion = model.actor(prepare_inputs(data.observations, model.config.network.flow_scale), data.indices)
            features = model.critic.point_features(data.observations, data.indices)
            q1 = model.critic.q_maps(features, motion)[0]
            rows = torch.arange(q1.shape[0])
            point, leg = data.actions[:, 0].round().long(), data.actions[:, 1].round().long()
            prior_q = model.critic.q_at(features[rows, point], data.actions[:, 2:], leg)[0]
            q1[rows, point, leg] = -float("inf")
        return float((prior_q > q1.reshape(q1.shape[0], -1).max(dim=1).values).float().mean())

    model, _ = _tiny_model(n_envs=1, learning_starts=1000, exploration_noise=0.0, learning_rate=1e-3)
    model.behaviour_prior, model.prior_fraction = PlanningPolicy(legs=model.config.legs), 1.0
    model.learn(24)
    torch.manual_seed(0)
    data = model.replay_buffer.sample(24)
    before = prior_ranked_first(model, data)
    model.prior_margin_weight, model.prior_margin = 1.0, 0.1
    assert float(model._prior_margin_loss(data).detach()) >= 0.0
    for _ in range(60):
        model.critic_update(data)
    assert prior_ranked_first(model, data) >= max(0.8, before + 0.3)
    assert model._margin_losses and min(model._margin_losses) >= 0.0
    model.prior_margin = -0.1
    with pytest.raises(ValueError, match="prior_margin"):
        model.critic_update(data)


def test_a_buffer_pickled_without_prior_marks_loads_unmarked():
    import pickle

    model, _ = _tiny_model(n_envs=2, learning_starts=1000)
    model.learn(6)
    old = model.replay_buffer
    state = dict(old.__dict__)
    del state["from_prior"]  # as pcpolicy 0.1.4 pickled it
    legacy = object.__new__(type(old))
    legacy.__dict__.update(state)
    loaded = pickle.loads(pickle.dumps(legacy))
    assert loaded.from_prior.shape == (old.buffer_size, old.n_envs) and not loaded.from_prior.any()
    assert loaded.sample(4).from_prior.tolist() == [0.0] * 4


def test_learn_without_a_logger_writes_no_folder(tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    monkeypatch.delenv("SB3_LOGDIR", raising=False)
    model, _ = _tiny_model()
    model.learn(6)
    model.learn(6, reset_num_timesteps=False)
    assert list(tmp_path.iterdir()) == []
    assert model.logger.dir is None


class _RecordingRelabeller:
    """Relabels each transition of an episode once, with a marked reward 10 + step and a zero flow, and records the
    episodes it was given."""

    def __init__(self, n_object, truncate=False):
        self.n_object, self.truncate, self.episodes = n_object, truncate, []

    def __call__(self, episode):
        from pcpolicy import RelabelledTransition

        self.episodes.append(episode)
        zero = np.zeros((self.n_object, 3), dtype=np.float32)
        return [RelabelledTransition(step=t, goal_flow=zero + 0.01 * t, next_goal_flow=zero - 0.01 * t,
                                     reward=10.0 + t, terminated=not self.truncate, truncated=self.truncate)
                for t in range(len(episode))]


def test_goal_relabeller_sees_each_ended_episode_and_its_transitions_land_beside_the_real_ones():
    model, _ = _tiny_model(n_envs=2, learning_starts=1000)
    relabeller = _RecordingRelabeller(model.config.n_object)
    model.goal_relabeller = relabeller
    model.learn(30)
    buffer, stored = model.replay_buffer, model.replay_buffer.pos
    rewards = buffer.rewards[:stored]
    relabelled = rewards >= 10.0
    # Each ended episode was given once, in order: only its last transition ends it.
    assert relabeller.episodes and all(1 <= len(episode) <= 3 for episode in relabeller.episodes)
    for episode in relabeller.episodes:
        assert all(not (t.terminated or t.truncated) for t in episode[:-1])
        assert episode[-1].terminated or episode[-1].truncated
        for before, after in zip(episode[:-1], episode[1:], strict=True):  # consecutive: one's next is the other
            np.testing.assert_array_equal(before.next_observation["object_points"], after.observation["object_points"])
    n_given = sum(len(episode) for episode in relabeller.episodes)
    assert len(model._relabelled) < 2  # stored two at a time, one vector step of 2 envs
    assert model.relabelled_transitions == relabelled.sum() == n_given - len(model._relabelled)
    assert (~relabelled).sum() == 30  # the real transitions are all there too
    # A relabelled transition keeps the real one's points, action and indices; its flow, reward and end are new.
    real = {(buffer.actions[r, e].tobytes(), buffer.observations["object_points"][r, e].tobytes()): (r, e)
            for r, e in zip(*np.nonzero(~relabelled), strict=True)}
    for r, e in zip(*np.nonzero(relabelled), strict=True):
        rr, ee = real[(buffer.actions[r, e].tobytes(), buffer.observations["object_points"][r, e].tobytes())]
        step = round(float(rewards[r, e]) - 10.0)
        np.testing.assert_allclose(buffer.observations["goal_flow"][r, e], 0.01 * step, atol=1e-7)
        np.testing.assert_allclose(buffer.next_observations["goal_flow"][r, e], -0.01 * step, atol=1e-7)
        np.testing.assert_array_equal(buffer.next_observations["object_points"][r, e],
                                      buffer.next_observations["object_points"][rr, ee])
        for name in buffer.indices:
            np.testing.assert_array_equal(buffer.indices[name][r, e], buffer.indices[name][rr, ee])
            np.testing.assert_array_equal(buffer.next_indices[name][r, e], buffer.next_indices[name][rr, ee])
        assert buffer.dones[r, e] and not buffer.timeouts[r, e] and not buffer.from_prior[r, e]


def test_truncated_relabelled_transitions_are_stored_as_time_limits():
    model, _ = _tiny_model(n_envs=2, learning_starts=1000)
    model.goal_relabeller = _RecordingRelabeller(model.config.n_object, truncate=True)
    model.learn(20)
    relabelled = model.replay_buffer.rewards[: model.replay_buffer.pos] >= 10.0
    assert relabelled.any()
    assert model.replay_buffer.dones[: model.replay_buffer.pos][relabelled].all()
    assert model.replay_buffer.timeouts[: model.replay_buffer.pos][relabelled].all()  # bootstrapped, not terminal
    assert model.replay_buffer.sample(32).dones.max() <= 1.0


@pytest.mark.parametrize("bad, message", [
    ({"step": 5}, "step 5"),
    ({"goal_flow": np.zeros((3, 3))}, "goal_flow must have shape"),
    ({"next_goal_flow": np.full((32, 3), np.nan)}, "next_goal_flow holds NaN"),
    ({"reward": float("nan")}, "non-finite reward"),
    ({"terminated": True, "truncated": True}, "either terminated or truncated"),
])
def test_a_bad_relabelled_transition_raises_naming_the_problem(bad, message):
    from pcpolicy import RelabelledTransition

    model, _ = _tiny_model(n_envs=1, learning_starts=1000)
    good = {"step": 0, "goal_flow": np.zeros((32, 3)), "next_goal_flow": np.zeros((32, 3)), "reward": 0.0,
            "terminated": True, "truncated": False}
    model.goal_relabeller = lambda episode: [RelabelledTransition(**(good | bad))]
    with pytest.raises(ValueError, match=message):
        model.learn(10)
    model.goal_relabeller = lambda episode: [("not", "a", "transition")]
    with pytest.raises(TypeError, match="RelabelledTransition"):
        model.learn(10)


class _RefusingFilter:
    """Refuses every exploring action at an even point, replacing it by the next point, and reports each refusal
    with a marker reward."""

    def __init__(self, reward=20.0):
        self.reward, self.last_refused, self.calls = reward, [], 0

    def __call__(self, vectors, choice):
        from pcpolicy import RefusedAction

        self.calls += 1
        vectors, self.last_refused = vectors.copy(), []
        for i, vector in enumerate(vectors):
            if int(vector[0]) % 2 == 0:
                self.last_refused.append(RefusedAction(env_index=i, action=vector.copy(), reward=self.reward))
                vectors[i, 0] = vector[0] + 1
        return vectors


class _ReportingFilter:
    """Changes no action and reports one given refusal at every call."""

    def __init__(self, report):
        self.report, self.last_refused = report, []

    def __call__(self, vectors, choice):
        self.last_refused = [self.report]
        return vectors


def test_refused_actions_are_stored_as_wasted_steps_beside_the_real_ones():
    model, _ = _tiny_model(n_envs=2, learning_starts=4)
    model.action_filter = refusing = _RefusingFilter()
    model.store_refused_actions = True
    model.learn(30)
    buffer, stored = model.replay_buffer, model.replay_buffer.pos
    refused = buffer.rewards[:stored] == 20.0
    assert refusing.calls > 0 and refused.any()
    assert (~refused).sum() == 30  # every real transition is there too
    assert model.refused_transitions == refused.sum() and len(model._refused) < 2
    for r, e in zip(*np.nonzero(refused), strict=True):
        assert int(buffer.actions[r, e, 0]) % 2 == 0  # the refused pair, not its replacement
        for name in buffer.observations:  # a wasted step: back to the observation it was refused at
            np.testing.assert_array_equal(buffer.next_observations[name][r, e], buffer.observations[name][r, e])
        for name in buffer.indices:
            np.testing.assert_array_equal(buffer.next_indices[name][r, e], buffer.indices[name][r, e])
        assert not buffer.dones[r, e] and not buffer.from_prior[r, e]
    # executed actions are the replacements: no real transition acts at an even point after the warm-up
    real_points = buffer.actions[:stored][~refused][:, 0].astype(int)
    assert (real_points % 2 == 1).sum() >= refused.sum()


def test_storing_refused_actions_needs_a_filter_that_reports_them_and_checks_them():
    from pcpolicy import RefusedAction

    model, _ = _tiny_model(n_envs=1, learning_starts=2)
    model.action_filter = lambda vectors, choice: vectors
    model.store_refused_actions = True
    with pytest.raises(ValueError, match="last_refused"):
        model.learn(6)
    for bad, error, message in [
        (RefusedAction(env_index=3, action=np.zeros(5), reward=0.0), ValueError, "env 3 of 1"),
        (RefusedAction(env_index=0, action=np.zeros(4), reward=0.0), ValueError, r"finite \(5,\) action"),
        (RefusedAction(env_index=0, action=np.zeros(5), reward=float("nan")), ValueError, "reward must be finite"),
        (("not", "a", "refusal"), TypeError, "RefusedAction"),
    ]:
        model, _ = _tiny_model(n_envs=1, learning_starts=2)
        model.action_filter = _ReportingFilter(bad)
        model.store_refused_actions = True
        with pytest.raises(error, match=message):
            model.learn(6)
