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


def test_push_turn_sign_reads_the_lever_of_a_push():
    from legmanip.perception import push_turn_sign

    centroid, forward = np.zeros(3), np.array([0.05, 0.0, 0.0])
    # Pushed forward on its left side (+y) a box turns clockwise, on its right side counter-clockwise
    assert push_turn_sign(np.array([-0.03, 0.02, 0.0]), centroid, forward, 0.01) == -1
    assert push_turn_sign(np.array([-0.03, -0.02, 0.0]), centroid, forward, 0.01) == 1
    assert push_turn_sign(np.array([-0.03, 0.005, 0.0]), centroid, forward, 0.01) == 0  # lever too short to tell
    assert push_turn_sign(np.array([-0.03, 0.02, 0.0]), centroid, np.array([0.01, 0.0, 0.05]), 0.01) == 0  # a flip
    assert push_turn_sign(np.array([-0.03, 0.02, 0.0]), centroid, np.zeros(3), 0.01) == 0


def test_yaw_about_deg_is_the_signed_turn_about_an_axis():
    from legmanip.geometry import rotation_about_axis
    from legmanip.perception import yaw_about_deg

    up = np.array([0.0, 0.0, 1.0])
    for degrees in (-120.0, -20.0, 0.0, 35.0, 179.0):
        rotation = rotation_about_axis("z", np.radians(degrees))[:3, :3]
        assert yaw_about_deg(rotation, up) == pytest.approx(degrees, abs=1e-6)
    assert yaw_about_deg(rotation_about_axis("x", np.radians(60.0))[:3, :3], up) == pytest.approx(0.0, abs=1e-6)
    assert yaw_about_deg(rotation_about_axis("z", np.pi)[:3, :3], up) == pytest.approx(180.0, abs=1e-6)


def test_tracking_drops_candidates_turned_against_the_push():
    """A near-cube turned +70 degrees by a push fits its 90-degree twin turned -20 degrees as well; the push's lever
    says the object turned counter-clockwise, so the tracker keeps the +70."""
    import ptreg
    from legmanip.geometry import make_transform, rotation_about_axis
    from legmanip.perception import TrackingPose

    def turned(degrees, score):  # T_goal_current of an object turned by `degrees` from the goal's pose
        transform = make_transform(rotation_about_axis("z", np.radians(-degrees)), np.zeros(3))
        return ptreg.Hypothesis(index=0, transform=transform, flow=0.0, chamfer=0.004, score=score)

    twin, truth = turned(-20.0, 20.0), turned(70.0, 70.0)
    result = ptreg.RegistrationResult(transform=twin.transform, fitness=1.0, inlier_rmse=0.0, method="test",
                                      seconds=0.0, hypotheses=(twin, truth), chosen=0)
    tracker = TrackingPose()
    tracker._relative_world = np.eye(4)
    tracker._expected_turn = (1, np.array([0.0, 0.0, 1.0]))
    np.testing.assert_allclose(tracker._agreeing_with_push(result, np.eye(4)), truth.transform)
    tracker._expected_turn = (-1, np.array([0.0, 0.0, 1.0]))
    np.testing.assert_allclose(tracker._agreeing_with_push(result, np.eye(4)), twin.transform)


def test_push_flips_needs_a_goal_tilt_a_high_contact_and_a_torque_the_goal_way():
    from legmanip.perception import push_flips

    up, centroid = np.array([0.0, 0.0, 1.0]), np.zeros(3)
    goal_up = np.array([0.0, -1.0, 0.0])  # the goal lays the object's up axis along -y: a flip to the right
    top_left, right = np.array([0.0, 0.02, 0.03]), np.array([0.0, -0.04, 0.0])
    assert push_flips(top_left, centroid, right, up, goal_up, 45.0)
    assert not push_flips(top_left, centroid, -right, up, goal_up, 45.0)  # tips it the other way
    assert not push_flips(top_left * [1, 1, -1], centroid, right, up, goal_up, 45.0)  # below the centroid: a push
    assert not push_flips(top_left, centroid, right, up, up, 45.0)  # the goal keeps it upright
    tilted_30 = np.array([0.0, -np.sin(np.radians(30.0)), np.cos(np.radians(30.0))])
    assert not push_flips(top_left, centroid, right, up, tilted_30, 45.0)


def test_tracking_expects_a_flip_from_a_tipping_push_and_then_trusts_its_last_estimate_less(monkeypatch):
    """On box-flip-push's first frame the goal still tilts the box by 90 degrees; a push at its top toward the flip
    sets the penalty on the last estimate for the next frame only, a push low on its back does not. In a flip
    episode ICP also starts at the goal's rotation, centred, in every frame; in a push episode neither happens."""
    import ptreg
    from legmanip.geometry import transform_points

    env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", pose_source="tracking:icp"))
    obs, _ = env.reset(seed=0)
    tracker, scene = env.pose_source, env.scene
    points = obs["object_points"].astype(np.float64)
    base = scene.base_pose()
    relative = np.linalg.inv(base) @ tracker._relative_world @ base
    top = points[np.argmax(points[:, 2])]
    # where the top goes at the goal, relative to the centroid's move: the flip's direction
    flow_top = transform_points(relative, top[None])[0] - top
    flow_mean = (transform_points(relative, points) - points).mean(axis=0)
    flip_way = np.array([*(flow_top - flow_mean)[:2], 0.0])
    tracker.expect_push(scene, points, top, 0.05 * flip_way / np.linalg.norm(flip_way))
    assert tracker._flip_expected
    tracker.expect_push(scene, points, points[np.argmin(points[:, 2])], np.array([0.05, 0.0, 0.0]))
    assert not tracker._flip_expected
    tracker.expect_push(scene, points, top, 0.05 * flip_way / np.linalg.norm(flip_way))
    calls = []
    register_near = ptreg.register_near

    def spy(*args, **kwargs):
        calls.append((kwargs["prior_penalty_deg"][:2], kwargs["recentre"][:2]))  # the last estimate, the goal
        return register_near(*args, **kwargs)

    monkeypatch.setattr(ptreg, "register_near", spy)
    tracker._at_start = False
    tracker.relative_goal_base(scene, points)
    tracker.relative_goal_base(scene, points)
    assert calls == [([tracker.flip_bias_deg, 0.0], [False, True]), ([0.0, 0.0], [False, True])]
    tracker.start_episode(scene)
    assert tracker._flip_goal  # the goal of box-flip-push flips the box
    push_env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy", pose_source="tracking:icp"))
    push_obs, _ = push_env.reset(seed=0)
    assert not push_env.pose_source._flip_goal
    push_points = push_obs["object_points"].astype(np.float64)
    push_env.pose_source.expect_push(push_env.scene, push_points, push_points[np.argmax(push_points[:, 2])],
                                     np.array([0.05, 0.0, 0.0]))
    assert not push_env.pose_source._flip_expected  # no flip is expected where the goal flips nothing
    push_env.close()
    with pytest.raises(ValueError, match="flip_bias_deg"):
        make_pose_source("tracking:icp", flip_bias_deg=-1.0)
    env.close()


def test_tracking_follows_a_big_turn_from_its_turned_priors():
    """An object turned 65 degrees (and moved 3 cm) since the last frame: plain ICP from the last estimate is a
    centimetre or more off (10-53 mm on seeds 0-3), the turned priors' recentred starts track it."""
    from legmanip.geometry import rotation_about_axis

    for seed in range(2):
        env = LegManipEnv(EnvConfig(task="multi-push-fixed", fidelity="proxy", pose_source="tracking:icp"))
        assert env.pose_source.turn_samples_deg == (45.0, 90.0)
        env.reset(seed=seed)
        scene = env.scene
        turned = scene.object_pose()
        turned[:3, :3] = rotation_about_axis("z", np.radians(65.0)) @ turned[:3, :3]
        turned[:3, 3] += [0.03, 0.01, 0.0]
        scene.sim.set_object_pose(scene.object_name, turned)
        observation = env._observe()
        points = observation.object_points.astype(np.float64)
        error = np.linalg.norm(observation.goal_flow - _true_flow(env, points), axis=1).mean()
        assert error < 0.006, f"tracked flow {error * 1000:.1f} mm off after a 65-degree turn (seed {seed})"
        env.close()
    with pytest.raises(ValueError, match="turn_samples_deg"):
        make_pose_source("tracking:icp", turn_samples_deg=(0.0,))
