"""Hindsight relabelling recomputes a real episode's steps under another goal from the poses the env records."""

from __future__ import annotations

import numpy as np
import pytest

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.relabel import FutureGoalRelabeller, relabel_step


def _back_centre_index(points: np.ndarray) -> int:
    back = np.flatnonzero(points[:, 0] < points[:, 0].min() + 0.01)
    return int(back[np.argmin(np.linalg.norm(points[back] - points[back].mean(axis=0), axis=1))])


@pytest.fixture(scope="module", params=[0.0, 0.1], ids=["paper-reward", "step-cost"])
def episode(request):
    """Two forward pushes of box-push-fixed (proxy, MuJoCo) as EpisodeTransitions, with the env's flows; with the
    paper's reward and with a cost per unfinished step (EnvConfig.step_cost), which the relabeller must apply too."""
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy", relabel_info=True, step_cost=request.param))
    obs, _ = env.reset(seed=3)
    transitions = []
    for step in range(2):
        action = pcpolicy.spaces.encode_action(pcpolicy.Action(
            leg="FL", point_index=_back_centre_index(obs["object_points"]), motion=np.array([0.6, 0.0, 0.0])), ("FL",))
        next_obs, reward, terminated, truncated, info = env.step(action)
        transitions.append(pcpolicy.EpisodeTransition(observation=obs, next_observation=next_obs, action=action,
                                                      reward=reward, terminated=terminated,
                                                      truncated=truncated or step == 1, info=info))
        obs = next_obs
    env.close()
    return transitions


def test_relabelling_with_the_episodes_own_goal_gives_back_the_envs_flows_and_rewards(episode):
    moved = episode[0].info["relabel"]["object_pose"][:3, 3] - episode[0].info["relabel"]["object_pose_before"][:3, 3]
    assert moved[0] > 0.02  # the pushes moved the box: the poses before and after differ
    for step, transition in enumerate(episode):
        goal = transition.info["relabel"]["goal_pose"]
        item = relabel_step(transition, step, goal, last=step == len(episode) - 1)
        np.testing.assert_allclose(item.goal_flow, transition.observation["goal_flow"], atol=1e-6)
        np.testing.assert_allclose(item.next_goal_flow, transition.next_observation["goal_flow"], atol=1e-6)
        assert item.reward == pytest.approx(transition.reward, abs=1e-9)
        assert item.terminated == transition.terminated == transition.info["is_success"]


def test_the_pose_a_push_reached_is_a_goal_that_push_reaches(episode):
    first = episode[0]
    item = relabel_step(first, 0, first.info["relabel"]["object_pose"], last=False)
    assert item.terminated and not item.truncated
    assert item.reward == pytest.approx(-first.info["relabel"]["penalty"], abs=1e-9)
    np.testing.assert_allclose(item.next_goal_flow, 0.0, atol=1e-6)  # nothing left to do at the next observation
    # The same goal seen from the step before: the flow is the push's own displacement of every point.
    displacement = first.info["relabel"]["object_pose"][:3, 3] - first.info["relabel"]["object_pose_before"][:3, 3]
    np.testing.assert_allclose(item.goal_flow.mean(axis=0)[:2], displacement[:2], atol=0.01)
    # The second step under the pose the first reached: a goal already reached before acting is left out.
    assert relabel_step(episode[1], 1, first.info["relabel"]["object_pose"], last=True) is None


def test_a_later_reached_pose_not_reached_at_the_last_step_is_cut_off_not_terminal(episode):
    # A goal 5 cm beyond the last reached pose is not reached at the last step: a time limit there (bootstrapped).
    beyond = episode[-1].info["relabel"]["object_pose"].copy()
    beyond[0, 3] += 0.05
    item = relabel_step(episode[-1], 1, beyond, last=True)
    assert not item.terminated and item.truncated and item.reward < -0.04
    item = relabel_step(episode[0], 0, beyond, last=False)
    assert not item.terminated and not item.truncated


def test_the_future_relabeller_draws_goals_from_the_same_or_later_steps(episode):
    relabelled = FutureGoalRelabeller(k=2, seed=0)(episode)
    by_step = {}
    for item in relabelled:
        by_step.setdefault(item.step, []).append(item)
    assert len(by_step.get(0, [])) >= 1 and len(by_step.get(1, [])) <= 1  # the last step has one later goal
    assert all(isinstance(item, pcpolicy.RelabelledTransition) for item in relabelled)
    with pytest.raises(ValueError, match="k must be"):
        FutureGoalRelabeller(k=0)
    with pytest.raises(ValueError, match="min_goal_flow_m"):
        FutureGoalRelabeller(k=1, min_goal_flow_m=float("nan"))
    stripped = [transition._replace(info={}) for transition in episode]
    with pytest.raises(ValueError, match="relabel_info=True"):
        FutureGoalRelabeller(k=1)(stripped)


def test_goals_nearer_than_the_minimum_are_left_out(episode):
    first = episode[0]
    reached = first.info["relabel"]["object_pose"]
    displacement = np.linalg.norm(reached[:3, 3] - first.info["relabel"]["object_pose_before"][:3, 3])
    assert relabel_step(first, 0, reached, last=False, min_goal_flow_m=displacement - 0.01) is not None
    assert relabel_step(first, 0, reached, last=False, min_goal_flow_m=displacement + 0.01) is None
    everything = FutureGoalRelabeller(k=2, seed=0)(episode)
    assert FutureGoalRelabeller(k=2, seed=0, min_goal_flow_m=1.0)(episode) == [] != everything
