"""The reachability filter acts on the best-scoring pair the controller accepts, and asks the real env."""

from __future__ import annotations

import numpy as np
import pytest

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.reach_filter import ReachabilityFilter, ranked_pairs, scored_maps
from legmanip.train import RolloutReachFilter

N = 64


class ScriptedReach:
    """Stands in for the env: pairs in `unreachable` {(point, leg_name)} fail, all others pass."""

    def __init__(self, unreachable, unreachable_reward=-0.12 - 0.1):
        self.unreachable = set(unreachable)
        self.unreachable_reward = unreachable_reward
        self.calls = []

    def unreachable_step_reward(self):
        return self.unreachable_reward

    def reachable_actions(self, leg, point_indices, motions):
        assert motions.shape == (len(point_indices), 3)
        self.calls.append((leg, list(map(int, point_indices))))
        return np.array([(int(p), leg) not in self.unreachable for p in point_indices])


@pytest.fixture(scope="module")
def policy():
    return pcpolicy.Policy.create(pcpolicy.HybridTD3Config(legs=("FL", "FR"), n_object=N, n_background=N), seed=0)


@pytest.fixture(scope="module")
def observation():
    rng = np.random.default_rng(0)
    points = rng.uniform([0.25, -0.1, -0.28], [0.35, 0.1, -0.2], size=(N, 3)).astype(np.float32)
    background = rng.uniform([0.2, -0.3, -0.29], [0.6, 0.3, -0.28], size=(N, 3)).astype(np.float32)
    return pcpolicy.Observation(object_points=points, background_points=background,
                                goal_flow=np.tile(np.float32([0.15, 0.0, 0.0]), (N, 1)))


def _ranking(policy, observation):
    scores, motions = scored_maps(policy, observation)
    order = np.argsort(-scores, axis=None, kind="stable")
    return [np.unravel_index(k, scores.shape) for k in order], motions


def test_skips_unreachable_top_pairs_for_the_best_reachable_one(policy, observation):
    ranking, motions = _ranking(policy, observation)
    blocked = [(int(p), policy.legs[int(leg)]) for p, leg in ranking[:3]]
    chooser = ReachabilityFilter(policy, ScriptedReach(blocked), chunk=2)
    action = chooser.act(observation)
    point, leg = ranking[3]
    assert (action.point_index, action.leg) == (int(point), policy.legs[int(leg)])
    np.testing.assert_allclose(action.motion, motions[point, leg], atol=1e-6)
    assert chooser.stats() == {"tested": 4, "skipped_top": 1, "none_reachable": 0}
    # with nothing blocked it is the plain greedy policy
    filtered, greedy = ReachabilityFilter(policy, ScriptedReach([])).act(observation), policy.act(observation)
    assert (filtered.point_index, filtered.leg) == (greedy.point_index, greedy.leg)
    np.testing.assert_allclose(filtered.motion, greedy.motion)


def test_falls_back_to_the_top_pair_when_nothing_tested_is_reachable(policy, observation):
    ranking, _ = _ranking(policy, observation)
    everything = [(p, leg) for p in range(N) for leg in policy.legs]
    chooser = ReachabilityFilter(policy, ScriptedReach(everything), max_candidates=5)
    action = chooser.act(observation)
    assert (action.point_index, action.leg) == (int(ranking[0][0]), policy.legs[int(ranking[0][1])])
    assert chooser.stats() == {"tested": 5, "skipped_top": 0, "none_reachable": 1}


def test_bad_arguments_and_unrankable_policies_raise(policy, observation):
    with pytest.raises(ValueError, match="max_candidates"):
        ReachabilityFilter(policy, ScriptedReach([]), max_candidates=0)
    planner = pcpolicy.PlanningPolicy(legs=("FL",), motion_scale=0.12)
    with pytest.raises(TypeError, match="does not rank"):
        ReachabilityFilter(planner, ScriptedReach([])).act(observation)


def test_env_answers_with_the_controllers_test():
    env = LegManipEnv(EnvConfig(task="box-push-fixed", sim="mujoco", fidelity="proxy", legs=("FL", "FR")))
    obs, _ = env.reset(seed=0)
    points = env.observation.object_points
    back = np.flatnonzero(points[:, 0] < points[:, 0].min() + 0.01)
    forward = np.tile([1.0, 0.0, 0.0], (len(back), 1))
    assert env.reachable_actions("FL", back, forward).any()
    with pytest.raises(ValueError, match="not one of this env's legs"):
        env.reachable_actions("RL", back, forward)
    # a pair the env calls reachable is executed, not refused
    k = int(back[np.argmax(env.reachable_actions("FL", back, forward))])
    action = pcpolicy.Action(leg="FL", point_index=k, motion=np.array([1.0, 0.0, 0.0]))
    _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL", "FR")))
    assert not info["unreachable"]
    env.close()


class ScriptedVecEnv:
    """Stands in for a VecEnv of ScriptedReach envs (SB3's env_method signature)."""

    def __init__(self, envs):
        self.envs = envs

    def env_method(self, name, *args, indices):
        return [getattr(self.envs[i], name)(*args) for i in indices]


def _two_env_rollout(policy, observation):
    """Returns (motions (N, L, 3), a two-env LocationChoice, its action vectors (2, 5)): env 0 samples point 3 on
    the first leg, env 1 point 5 on the second, both at the actor's motion."""
    scores, motions = scored_maps(policy, observation)
    choice = pcpolicy.maps.LocationChoice(point_index=np.array([3, 5]), leg_index=np.array([0, 1]),
                                          motion=motions[[3, 5], [0, 1]], q_map=np.stack([scores, scores]),
                                          motion_map=np.stack([motions, motions]))
    vectors = np.stack([pcpolicy.spaces.encode_action(pcpolicy.Action(leg=policy.legs[leg], point_index=p,
                                                                      motion=motions[p, leg]), policy.legs)
                        for p, leg in ((3, 0), (5, 1))])
    return motions, choice, vectors


def test_rollout_filter_without_draws_takes_the_best_reachable_pair_in_evaluations_order(policy, observation):
    motions, choice, vectors = _two_env_rollout(policy, observation)
    blocked = [(p, "FR") for p in range(N)] + [(5, "FL")]
    venv = ScriptedVecEnv([ScriptedReach([]), ScriptedReach(blocked)])
    out = RolloutReachFilter(venv, policy.legs, beta=0.05, motion_noise=0.0, seed=0, draws=0)(vectors, choice)
    best = next((int(p), int(g)) for p, g in ranked_pairs(choice.q_map[1], 32)
                if (int(p), policy.legs[int(g)]) not in blocked)
    assert (int(out[1, 0]), int(out[1, 1])) == best
    np.testing.assert_allclose(out[1, 2:], motions[best], atol=1e-6)


def test_rollout_filter_replaces_only_unreachable_samples(policy, observation):
    motions, choice, vectors = _two_env_rollout(policy, observation)
    # env 0 can reach everything; env 1 nothing on FR and not point 5 on FL
    blocked = [(p, "FR") for p in range(N)] + [(5, "FL")]
    venv = ScriptedVecEnv([ScriptedReach([]), ScriptedReach(blocked)])
    rollout_filter = RolloutReachFilter(venv, policy.legs, beta=0.05, motion_noise=0.0, seed=0)
    out = rollout_filter(vectors, choice)
    np.testing.assert_array_equal(out[0], vectors[0])
    point, leg = int(out[1, 0]), int(out[1, 1])
    assert policy.legs[leg] == "FL" and point != 5
    np.testing.assert_allclose(out[1, 2:], motions[point, leg], atol=1e-6)
    assert rollout_filter.replaced == 1 and rollout_filter.kept_unreachable == 0
    # nothing reachable anywhere: the action stays and is counted
    nowhere = ScriptedVecEnv([ScriptedReach([(p, g) for p in range(N) for g in policy.legs])] * 2)
    stuck = RolloutReachFilter(nowhere, policy.legs, beta=0.05, motion_noise=0.0, seed=0)
    np.testing.assert_array_equal(stuck(vectors, choice), vectors)
    assert stuck.kept_unreachable == 2


def test_rollout_filter_reports_each_replaced_action_with_the_reward_of_an_unreachable_step(policy, observation):
    _, choice, vectors = _two_env_rollout(policy, observation)
    venv = ScriptedVecEnv([ScriptedReach([]), ScriptedReach([(p, "FR") for p in range(N)] + [(5, "FL")])])
    rollout_filter = RolloutReachFilter(venv, policy.legs, beta=0.05, motion_noise=0.0, seed=0, report_refusals=True)
    rollout_filter(vectors, choice)
    # env 1's sampled pair (point 5, FR) was refused: it is reported as it was sampled, with the env's reward for
    # an unreachable step (-flow - penalty - step cost: the scripted env's 0.12 m and 0.1)
    [refused] = rollout_filter.last_refused
    assert refused.env_index == 1 and refused.reward == pytest.approx(-0.12 - 0.1)
    np.testing.assert_array_equal(refused.action, vectors[1])
    rollout_filter(vectors[:1], choice)  # a call that replaces nothing reports nothing
    assert rollout_filter.last_refused == []
    # without report_refusals nothing is reported; a non-finite reward from the env is refused
    plain = RolloutReachFilter(venv, policy.legs, beta=0.05, motion_noise=0.0, seed=0)
    plain(vectors, choice)
    assert plain.last_refused == []
    broken = ScriptedVecEnv([ScriptedReach([]), ScriptedReach([(5, "FL")] + [(p, "FR") for p in range(N)],
                                                              unreachable_reward=float("nan"))])
    with pytest.raises(ValueError, match="non-finite reward"):
        RolloutReachFilter(broken, policy.legs, beta=0.05, motion_noise=0.0, seed=0, report_refusals=True)(
            vectors, choice)
