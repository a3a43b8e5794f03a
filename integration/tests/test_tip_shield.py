"""The tip shield: with the goal face up the policy ranks only low, level pushes; before that it is untouched."""

from __future__ import annotations

import numpy as np
import pytest

import pcpolicy
from legmanip.reach_filter import ReachabilityFilter, scored_maps
from legmanip.tip_shield import TipShield

N = 64


class AllReachable:
    def reachable_actions(self, leg, point_indices, motions):
        return np.ones(len(point_indices), dtype=bool)


class NoneReachable:
    def reachable_actions(self, leg, point_indices, motions):
        return np.zeros(len(point_indices), dtype=bool)


@pytest.fixture(scope="module")
def policy():
    return pcpolicy.Policy.create(pcpolicy.HybridTD3Config(legs=("FL", "FR"), n_object=N, n_background=N), seed=0)


def _observation(flip: bool) -> pcpolicy.Observation:
    """A 6 cm box cloud 30 cm ahead (z from the ground at -0.28 m); its goal 15 cm ahead, turned 90 deg about
    the x axis when `flip`."""
    rng = np.random.default_rng(0)
    points = rng.uniform([0.27, -0.03, -0.28], [0.33, 0.03, -0.22], size=(N, 3))
    centre = points.mean(axis=0)
    goal = points + np.array([0.15, 0.0, 0.0])
    if flip:
        turn = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
        goal = (points - centre) @ turn.T + centre + np.array([0.15, 0.0, 0.0])
    background = rng.uniform([0.2, -0.3, -0.29], [0.6, 0.3, -0.28], size=(N, 3))
    return pcpolicy.Observation(object_points=points.astype(np.float32),
                                background_points=background.astype(np.float32),
                                goal_flow=(goal - points).astype(np.float32))


def test_with_the_goal_face_up_only_low_level_pushes_are_ranked(policy):
    observation = _observation(flip=False)
    shield = TipShield(policy, max_contact_height_m=0.02)
    scores, motions = shield.scored_maps(observation)
    height = observation.object_points[:, 2] - observation.object_points[:, 2].min()
    high = height > 0.02
    assert high.any() and (~high).any()
    assert np.all(np.isneginf(scores[high])) and np.all(np.isfinite(scores[~high]))
    np.testing.assert_array_equal(motions[..., 2], 0.0)
    # the scores are the critic's, at those level motions
    np.testing.assert_allclose(scores[~high], policy.critic_map_at(observation, motions)[~high], rtol=1e-6)
    action = shield.act(observation)
    assert height[action.point_index] <= 0.02 and action.motion[2] == 0.0
    assert shield.stats() == {"acts": 1, "shielded": 1}


def test_while_a_flip_is_still_asked_for_the_policy_is_untouched(policy):
    observation = _observation(flip=True)
    shield = TipShield(policy)
    scores, motions = shield.scored_maps(observation)
    reference_scores, reference_motions = policy.maps(observation)
    np.testing.assert_array_equal(scores, reference_scores)
    np.testing.assert_array_equal(motions, reference_motions)
    action = shield.act(observation)
    expected = policy.act(observation)
    assert (action.leg, action.point_index) == (expected.leg, expected.point_index)
    assert shield.stats()["shielded"] == 0


def test_the_reachability_filter_never_picks_a_ruled_out_pair(policy):
    observation = _observation(flip=False)
    shield = TipShield(policy, max_contact_height_m=0.02)
    scores, _ = scored_maps(shield, observation)
    allowed = np.isfinite(scores).sum()
    # every allowed pair unreachable: the filter tests only allowed pairs, then falls back to the top allowed one
    filtered = ReachabilityFilter(shield, NoneReachable(), max_candidates=4 * N)
    action = filtered.act(observation)
    assert np.isfinite(scores[action.point_index, shield.legs.index(action.leg)])
    assert filtered.stats()["tested"] == allowed and filtered.stats()["none_reachable"] == 1
    assert np.isfinite(scores[ReachabilityFilter(shield, AllReachable()).act(observation).point_index].max())


def test_bad_arguments_are_named(policy):
    with pytest.raises(TypeError, match="critic-map"):
        TipShield(pcpolicy.PlanningPolicy(legs=("FL", "FR")))
    with pytest.raises(ValueError, match="tilt_deg"):
        TipShield(policy, tilt_deg=95.0)
    with pytest.raises(ValueError, match="max_contact_height_m"):
        TipShield(policy, max_contact_height_m=float("nan"))
