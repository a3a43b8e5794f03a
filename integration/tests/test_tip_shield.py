"""The tip shield: with the goal face up the policy ranks only low, level pushes; before that it is untouched."""

from __future__ import annotations

import numpy as np
import pytest
import torch

import pcpolicy
from legmanip.reach_filter import ReachabilityFilter, scored_maps
from legmanip.tip_shield import TipShield, TipShieldConstraint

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
    assert shield.stats() == {"acts": 2, "shielded": 2}  # scored_maps and act: one decision each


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


def test_the_acting_stack_puts_the_shield_inside_the_reach_filter_and_scores_by_the_shielded_map(policy):
    from legmanip.evaluate import acting_stack

    observation = _observation(flip=False)
    stack = acting_stack(policy, "ours", AllReachable(), tip_shield=True, reach_filter=True)
    assert isinstance(stack.policy, ReachabilityFilter) and stack.policy.policy is stack.shield
    assert stack.scorer is stack.shield.policy
    np.testing.assert_array_equal(stack.scorer.critic_map(observation), stack.shield.scored_maps(observation)[0])
    plain = acting_stack(policy, "ours", AllReachable(), tip_shield=False, reach_filter=False)
    assert plain.policy is policy and plain.shield is None and plain.scorer is policy
    planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"))
    scripted = acting_stack(planner, "planning", AllReachable(), tip_shield=False, reach_filter=True)
    assert scripted.policy is planner and scripted.scorer is None  # the planner ranks nothing: no filter, no map


def test_bad_arguments_are_named(policy):
    with pytest.raises(TypeError, match="critic-map"):
        TipShield(pcpolicy.PlanningPolicy(legs=("FL", "FR")))
    with pytest.raises(ValueError, match="tilt_deg"):
        TipShield(policy, tilt_deg=95.0)
    with pytest.raises(ValueError, match="max_contact_height_m"):
        TipShield(policy, max_contact_height_m=float("nan"))


def test_the_constraint_levels_low_pushes_only_where_the_goal_face_is_up():
    """Batched: the face-up observation gets level motions and low contacts; the flip is left as it is."""
    observations = [_observation(flip=False), _observation(flip=True)]
    batch = {key: torch.as_tensor(np.stack([getattr(o, key) for o in observations]))
             for key in ("object_points", "background_points", "goal_flow")}
    motion = torch.tanh(torch.randn(2, N, 2, 3, generator=torch.Generator().manual_seed(0)))
    constraint = TipShieldConstraint(max_contact_height_m=0.02)
    shielded, allowed = constraint(batch, motion)
    assert constraint.last_face_up.tolist() == [True, False]
    height = observations[0].object_points[:, 2] - observations[0].object_points[:, 2].min()
    np.testing.assert_array_equal(allowed[0].numpy(), np.repeat((height <= 0.02)[:, None], 2, axis=1))
    assert bool(allowed[1].all())
    np.testing.assert_array_equal(shielded[0, ..., 2].numpy(), 0.0)
    np.testing.assert_array_equal(shielded[0, ..., :2].numpy(), motion[0, ..., :2].numpy())
    np.testing.assert_array_equal(shielded[1].numpy(), motion[1].numpy())
    with pytest.raises(ValueError, match="tilt_deg"):
        TipShieldConstraint(tilt_deg=95.0)


def test_training_under_the_shield_records_it_and_resume_needs_it(tmp_path, capsys):
    """`legmanip train --tip-shield`: the model trains under the constraint, train_config.json records it, a
    resume without it is refused, and methods without a learned map and motion are refused."""
    import json

    from legmanip import train

    out = tmp_path / "run"
    args = ["--task", "box-push-fixed", "--method", "ours", "--steps", "4", "--learning-starts", "2", "--n-envs",
            "1", "--seed", "0", "--out", str(out), "--checkpoint-every", "2", "--buffer-size", "8", "--no-progress"]
    assert train.main([*args, "--tip-shield"]) == 0
    config = json.loads((out / "train_config.json").read_text())
    assert config["tip_shield"] == {"tilt_deg": 30.0, "max_contact_height_m": 0.035}
    with pytest.raises(SystemExit, match="tip_shield"):
        train.main([*args[:5], "6", *args[6:], "--resume"])
    assert train.main([*args[:5], "6", *args[6:], "--resume", "--tip-shield"]) == 0
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env_steps"] == 6
    with pytest.raises(SystemExit):
        train.main([*args[:3], "flow", *args[4:], "--out", str(tmp_path / "flow"), "--tip-shield"])


def test_tip_shield_error_names_the_refused_method():
    """eval and train share one check: methods without a learned map and motion are refused by name."""
    from legmanip.methods import SHIELDED_METHODS, tip_shield_error

    assert all(tip_shield_error(method) is None for method in SHIELDED_METHODS)
    for method in ("flow", "random-location", "planning"):
        assert method in tip_shield_error(method)
