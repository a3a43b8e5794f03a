"""The pose source is pluggable: registration of the camera's points gives the simulator's goal flow."""

from __future__ import annotations

import numpy as np
import pytest

from legmanip.env import EnvConfig, LegManipEnv
from legmanip.perception import GroundTruthPose, make_pose_source


def test_registered_goal_flow_matches_ground_truth_on_push_goals():
    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy", pose_source="registration:icp"))
    for seed in range(2):
        obs, _ = env.reset(seed=seed)
        truth = GroundTruthPose().relative_goal_base(env.scene)
        points = obs["object_points"].astype(np.float64)
        true_flow = points @ truth[:3, :3].T + truth[:3, 3] - points
        error = np.linalg.norm(obs["goal_flow"] - true_flow, axis=1).mean()
        assert error < 0.005, f"registered goal flow is {error * 1000:.1f} mm off (seed {seed})"
        assert env.pose_source.last_result is not None
    env.close()


def test_unknown_pose_source_is_named():
    with pytest.raises(ValueError, match="telepathy"):
        make_pose_source("telepathy")
    with pytest.raises(ValueError, match="observed object points"):
        make_pose_source("registration:icp").relative_goal_base(scene=None, observed_points_base=None)


def _true_flow(env, points):
    truth = GroundTruthPose().relative_goal_base(env.scene)
    return points @ truth[:3, :3].T + truth[:3, 3] - points


def test_tracking_starts_at_the_task_command_and_follows_a_push():
    """The first frame's goal flow is the command's (exact); after the planner's push, registration near the last
    estimate still gives the simulator's flow."""
    import pcpolicy
    from legmanip.evaluate import make_policy

    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy", pose_source="tracking:multi-icp+icp"))
    policy = make_policy("planning", "box-push-fixed", None, 0, env.executor_config.motion_scale_m)
    obs, _ = env.reset(seed=0)
    start_flow = obs["goal_flow"]
    np.testing.assert_allclose(start_flow, _true_flow(env, obs["object_points"].astype(np.float64)), atol=1e-5)
    assert env.pose_source.last_result is None  # nothing registered yet
    action = policy.act(pcpolicy.Observation.from_dict(obs))
    obs, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
    points = obs["object_points"].astype(np.float64)
    moved = np.linalg.norm(np.mean(start_flow, axis=0) - np.mean(obs["goal_flow"], axis=0))
    assert moved > 0.02, f"the push moved the box only {moved * 100:.1f} cm"
    error = np.linalg.norm(obs["goal_flow"] - _true_flow(env, points), axis=1).mean()
    assert error < 0.005, f"tracked goal flow is {error * 1000:.1f} mm off after a push"
    assert env.pose_source.last_result is not None
    env.close()


def test_tracking_refuses_a_scene_it_was_not_started_on():
    tracker = make_pose_source("tracking:icp")
    assert tracker.name == "tracking" and tracker.method == "icp"
    with pytest.raises(RuntimeError, match="start_episode"):
        tracker.relative_goal_base(scene=object(), observed_points_base=np.zeros((20, 3)))
    with pytest.raises(ValueError, match="tracks the object itself"):
        from legmanip.long_horizon import LongPushConfig, LongPushRunner

        LongPushRunner(LongPushConfig(pose_source="tracking"), policy=None)
