"""The environment runs the paper's loop in proxy fidelity: observe, push at a point, the box moves."""

from __future__ import annotations

import numpy as np
import pytest

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from ptreg.metrics import rotation_error_deg


def _back_centre_index(points: np.ndarray) -> int:
    """Index of an observed point on the box's back face, near its middle (a good push point for +x)."""
    back = points[:, 0] < points[:, 0].min() + 0.01
    centre = points[back].mean(axis=0)
    candidates = np.flatnonzero(back)
    return int(candidates[np.argmin(np.linalg.norm(points[candidates] - centre, axis=1))])


@pytest.mark.parametrize("sim", ["mujoco", "pybullet"])
def test_one_forward_push_moves_the_box_toward_the_goal(sim):
    env = LegManipEnv(EnvConfig(task="box-push-fixed", sim=sim, fidelity="proxy"))
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert info["mean_flow_m"] == pytest.approx(0.15, abs=0.01)
    # Goal flow on every observed point is the commanded 15 cm forward displacement.
    np.testing.assert_allclose(np.linalg.norm(obs["goal_flow"], axis=1), 0.15, atol=0.01)

    observation = pcpolicy.Observation.from_dict(obs)
    action = pcpolicy.Action(leg="FL", point_index=_back_centre_index(observation.object_points),
                             motion=np.array([1.0, 0.0, 0.0]))
    start = env.scene.object_pose()
    obs, reward, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, ("FL",)))
    moved = env.scene.object_pose()[:3, 3] - start[:3, 3]

    assert not info["unreachable"] and not info["fell"]
    assert moved[0] > 0.04, f"the box moved only {moved} m"
    assert info["mean_flow_m"] < 0.12
    assert reward == pytest.approx(-info["mean_flow_m"])
    assert info["primitive"]["contact_error_m"] < 0.02
    assert not truncated
    env.close()


def test_a_step_cost_is_paid_by_unfinished_steps_only():
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy", step_cost=0.1))
    obs, _ = env.reset(seed=0)
    action = pcpolicy.Action(leg="FL", point_index=_back_centre_index(obs["object_points"]),
                             motion=np.array([0.5, 0.0, 0.0]))  # 6 cm of the 15: the goal is not reached
    _, reward, terminated, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL",)))
    assert not info["is_success"] and not terminated
    assert reward == pytest.approx(-info["mean_flow_m"] - 0.1)
    # a step at an unreachable contact would move nothing: minus the flow now, the penalty and the cost
    assert env.unreachable_step_reward() == pytest.approx(-env.mean_flow() - 0.05 - 0.1)
    env.close()
    with pytest.raises(ValueError, match="step_cost"):
        EnvConfig(step_cost=-0.1)
    with pytest.raises(ValueError, match="step_cost"):
        EnvConfig(step_cost=float("nan"))


def test_bad_actions_raise_clear_errors():
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy"))
    env.reset(seed=1)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(4, dtype=np.float32))
    with pytest.raises(IndexError):
        env.step(np.array([400, 0, 1, 0, 0], dtype=np.float32))
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.array([0, 0, np.nan, 0, 0], dtype=np.float32))
    env.close()


def test_unknown_fidelity_is_named():
    with pytest.raises(ValueError, match="fidelity"):
        LegManipEnv(EnvConfig(fidelity="approximate"))


def test_a_lateral_push_at_the_top_edge_flips_the_box_toward_its_goal():
    env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR")))
    obs, _ = env.reset(seed=1)
    observation = pcpolicy.Observation.from_dict(obs)
    points, flow = observation.object_points, observation.goal_flow
    # Push where the top goes relative to the bottom (the flip's direction), from the top edge behind it.
    top = np.flatnonzero(points[:, 2] > points[:, 2].max() - 0.01)
    bottom = points[:, 2] < points[:, 2].min() + 0.01
    side = np.sign(flow[top, 1].mean() - flow[bottom, 1].mean())
    index = int(top[np.argmin(side * points[top, 1])])
    action = pcpolicy.Action(leg="FL", point_index=index, motion=np.array([0.0, side, 0.0]))
    start = env.scene.object_pose()
    _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL", "FR")))
    end = env.scene.object_pose()
    assert not info["unreachable"] and not info["fell"]
    assert rotation_error_deg(end, start) > 60.0  # tipped over, not slid
    assert rotation_error_deg(end, env.scene.goal_pose) < 30.0  # onto the goal's side
    env.close()


def _up_axis(pose: np.ndarray) -> tuple[int, int]:
    """(body axis, sign) of the box face pointing up in a 4x4 object-to-world pose."""
    axis = int(np.argmax(np.abs(pose[2, :3])))
    return axis, int(np.sign(pose[2, axis]))


@pytest.mark.parametrize("clearance, expected", [(None, "goal"), (0.0, "other")])
def test_the_planners_top_edge_push_flips_sideways_only_when_the_foot_rises_over_the_box(clearance, expected):
    """Episode 0 of box-flip-push (a 7.7 cm tall box): the planner pushes its far top edge sideways. With the
    task's approach clearance the box lands goal face up; with the straight approach (0) the foot strikes the
    near top edge on the way in and tips it forward, onto a face that is neither the start's nor the goal's."""
    from legmanip.evaluate import make_policy
    from legmanip.tasks import episodes

    overrides = () if clearance is None else (("approach_clearance_m", clearance),)
    env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                                executor_overrides=overrides))
    assert env.executor.controller_config.approach_clearance == pytest.approx(0.035 if clearance is None else 0.0)
    episode = episodes(env.task, 1, 0)[0]
    obs, _ = env.reset(seed=0, options={"episode": episode})
    start = env.scene.object_pose()
    action = make_policy("planning", "box-flip-push", None, 0, env.executor_config.motion_scale_m).act(
        pcpolicy.Observation.from_dict(obs))
    assert abs(action.motion[1]) > 0.9  # a sideways push
    _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
    assert not info["unreachable"] and not info["fell"]
    # The step reports when each part of the primitive began, in the order the foot path runs them.
    phases = info["primitive"]["phase_start_s"]
    order = ["lift", "approach", "touch", "push", "hold", "retract", "return"]
    assert list(phases) == order and all(phases[a] < phases[b] for a, b in zip(order[:-1], order[1:], strict=True))
    face, goal_face, start_face = _up_axis(env.scene.object_pose()), _up_axis(env.scene.goal_pose), _up_axis(start)
    got = "goal" if face == goal_face else "start" if face == start_face else "other"
    assert got == expected, (got, face, goal_face)
    env.close()


def test_tasks_set_their_executor_and_unknown_settings_are_named():
    from legmanip.env import executor_config_for
    from legmanip.executor import ExecutorConfig
    from legmanip.tasks import task_config

    flip = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy"))
    push = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy"))
    assert flip.executor_config.approach_clearance_m == pytest.approx(0.035)
    assert flip.executor_config.primitive_timeout_s == pytest.approx(8.0)
    assert push.executor.controller_config.approach_clearance == 0.0  # the push policies' straight approach
    assert push.executor_config == ExecutorConfig()
    with pytest.raises(ValueError, match="unknown executor settings.*'lift_speed'"):
        executor_config_for(ExecutorConfig(), task_config("box-push-fixed", executor_overrides=(("lift_speed", 1),)))
    flip.close()
    push.close()


def test_env_executor_overrides_win_over_the_tasks_and_are_checked():
    """A caller's executor_overrides apply after the task's: box-flip-push's clearance can be switched off and a
    push task's switched on; unknown names and bad command-line values are named."""
    from legmanip.env import executor_config_for, parse_executor_overrides
    from legmanip.executor import ExecutorConfig

    straight = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy",
                                     executor_overrides=(("approach_clearance_m", 0.0),)))
    assert straight.executor.controller_config.approach_clearance == 0.0
    assert straight.executor_config.primitive_timeout_s == pytest.approx(8.0)  # the task's other setting stays
    raised = EnvConfig(task="box-push-random", executor_overrides=parse_executor_overrides(
        ["approach_clearance_m=0.035", "primitive_timeout_s=7"])).executor_config()
    assert (raised.approach_clearance_m, raised.primitive_timeout_s) == (pytest.approx(0.035), pytest.approx(7.0))
    with pytest.raises(ValueError, match="executor_overrides overrides unknown executor settings.*'lift'"):
        executor_config_for(ExecutorConfig(), straight.task, (("lift", 0.1),))
    with pytest.raises(ValueError, match=r"\['settle_s'\] to values that are not finite numbers"):
        LegManipEnv(EnvConfig(task="box-push-random", executor_overrides=(("settle_s", float("nan")),)))
    for bad in ("approach_clearance_m", "lift=0.1", "approach_clearance_m=high", "settle_s=nan"):
        with pytest.raises(ValueError, match="executor override"):
            parse_executor_overrides([bad])
    straight.close()


def test_the_planning_flip_start_phase_begins_episodes_goal_face_up_and_counts_its_steps():
    """start_phase='planning-flip' (the curriculum for the push after a flip): episode 0 of box-flip-push, which
    the planner flips with the task's 3.5 cm approach clearance (above), begins goal face up after one step while
    the env's own executor keeps the caller's straight approach; bad settings are named."""
    from legmanip.flow import residual_tilt_deg
    from legmanip.tasks import episodes

    config = EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"), start_phase="planning-flip",
                       executor_overrides=(("approach_clearance_m", 0.0),))
    env = LegManipEnv(config)
    assert env.executor.controller_config.approach_clearance == 0.0
    obs, info = env.reset(seed=0, options={"episode": episodes(env.task, 1, 0)[0]})
    assert info["start_phase_ok"] and info["steps"] == 1 and not info["is_success"]
    assert _up_axis(env.scene.object_pose()) == _up_axis(env.scene.goal_pose)
    assert residual_tilt_deg(obs["object_points"], obs["goal_flow"]) < 30.0
    # Drawn episodes too begin goal face up (redrawn while the flip does not come up).
    obs, info = env.reset(seed=5)
    assert info["start_phase_ok"] and 1 <= info["steps"] <= 2
    assert residual_tilt_deg(obs["object_points"], obs["goal_flow"]) < 30.0
    env.close()
    with pytest.raises(ValueError, match="unknown start_phase 'flip'"):
        EnvConfig(task="box-flip-push", start_phase="flip")
    with pytest.raises(ValueError, match="needs a flip task, not 'box-push-random'"):
        LegManipEnv(EnvConfig(task="box-push-random", start_phase="planning-flip"))
    with pytest.raises(ValueError, match="start_tilt_deg"):
        EnvConfig(task="box-flip-push", start_phase="planning-flip", start_tilt_deg=0.0)


def test_the_policy_flip_start_phase_acts_at_most_its_steps_with_a_trained_policy():
    """start_phase='policy-flip' runs a trained policy (here the bundled box-push-random policy, which pushes
    rather than flips) behind the reachability filter: on a given episode it acts for START_PHASE_STEPS steps and
    reports that the goal face did not come up; a checkpoint for other legs and a missing one are named."""
    from legmanip.env import START_PHASE_STEPS
    from legmanip.evaluate import bundled_checkpoint
    from legmanip.tasks import episodes

    push = str(bundled_checkpoint("box-push-random", "ours"))
    env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR"),
                                start_phase="policy-flip", start_checkpoint=push))
    _, info = env.reset(seed=0, options={"episode": episodes(env.task, 1, 0)[0]})
    assert info["steps"] == START_PHASE_STEPS and not info["start_phase_ok"]
    assert env.executor is not env._start_executor  # the scoped swap put the env's own executor back
    env.close()
    with pytest.raises(ValueError, match="acts with legs"):
        LegManipEnv(EnvConfig(task="box-flip-push", legs=("FL",), start_phase="policy-flip", start_checkpoint=push))
    with pytest.raises(ValueError, match="needs a start_checkpoint"):
        EnvConfig(task="box-flip-push", start_phase="policy-flip")


def test_a_contact_standoff_makes_a_short_push_move_the_box_about_as_commanded():
    """A 2.4 cm push at the back face's centre: with the foot centre sent to the surface point the touch alone
    shoves the box further; with the foot's radius as standoff the box moves about the commanded distance."""
    moved = {}
    for standoff in (0.0, 0.023):
        env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy",
                                    executor_overrides=(("contact_standoff_m", standoff),)))
        obs, _ = env.reset(seed=0)
        observation = pcpolicy.Observation.from_dict(obs)
        action = pcpolicy.Action(leg="FL", point_index=_back_centre_index(observation.object_points),
                                 motion=np.array([0.2, 0.0, 0.0]))  # 0.2 x 12 cm
        start = env.scene.object_pose()[:3, 3].copy()
        _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL",)))
        assert not info["unreachable"] and not info["fell"]
        moved[standoff] = float(env.scene.object_pose()[0, 3] - start[0])
        env.close()
    assert moved[0.0] > 0.035, moved  # the 2.4 cm push plus the foot's radius and more
    assert 0.01 < moved[0.023] < 0.035, moved
    assert moved[0.023] < moved[0.0] - 0.01, moved


def test_foot_centre_targets_step_back_along_the_push_and_bad_standoffs_are_refused():
    from legmanip.executor import ExecutorConfig, foot_centre_targets

    contacts = np.array([[0.3, 0.0, -0.25], [0.3, 0.1, -0.25]])
    pushes = np.array([[0.12, 0.0, 0.0], [0.0, -0.06, 0.0]])
    np.testing.assert_allclose(foot_centre_targets(contacts, pushes, 0.02),
                               [[0.28, 0.0, -0.25], [0.3, 0.12, -0.25]])
    np.testing.assert_array_equal(foot_centre_targets(contacts, pushes, 0.0), contacts)
    with pytest.raises(ValueError, match="non-zero pushes"):
        foot_centre_targets(contacts, np.zeros((2, 3)), 0.02)
    for bad in (-0.01, 0.2, float("nan")):
        with pytest.raises(ValueError, match="contact_standoff_m"):
            ExecutorConfig(contact_standoff_m=bad)
    for bad in (0.0, -450.0, 1e5, float("inf")):
        with pytest.raises(ValueError, match="manipulation_kp_n_per_m"):
            ExecutorConfig(manipulation_kp_n_per_m=bad)


def test_a_push_reach_refuses_contacts_whose_push_the_workspace_would_stop_short_of_the_surface():
    """With push_reach_m the controller's test also asks for the point that far past the surface along the push
    (legctl's push_reach is the standoff plus it): along a line of contacts ahead of the foot, the far end that the
    plain test accepts is refused, and the rest is unchanged."""
    from legmanip.executor import ExecutorConfig, controller_config_for

    standoff, depth = 0.023, 0.01
    xs = np.linspace(0.30, 0.52, 45)
    contacts = np.c_[xs, np.full(len(xs), 0.13), np.full(len(xs), -0.25)]
    pushes = np.tile([0.04, 0.0, 0.0], (len(contacts), 1))
    reached = {}
    for reach in (0.0, depth):
        env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy",
                                    executor_overrides=(("contact_standoff_m", standoff), ("push_reach_m", reach))))
        env.reset(seed=0)
        assert env.executor.controller_config.push_reach == pytest.approx(standoff + reach if reach else 0.0)
        reached[reach] = env.executor.reachable(env.scene, "FL", contacts, pushes)
        env.close()
    assert reached[0.0][0] and not reached[0.0][-1]  # the line crosses the edge of the workspace
    assert not (reached[depth] & ~reached[0.0]).any()
    edge = {reach: contacts[reached[reach], 0].max() for reach in reached}
    assert edge[0.0] - edge[depth] == pytest.approx(standoff + depth, abs=0.006), edge
    assert controller_config_for(ExecutorConfig(push_reach_m=0.0, contact_standoff_m=standoff)).push_reach == 0.0
    for bad in (-0.01, 0.2, float("nan")):
        with pytest.raises(ValueError, match="push_reach_m"):
            ExecutorConfig(push_reach_m=bad)


def test_reset_to_episode_starts_the_episode_eval_runs_at_that_index():
    from legmanip.evaluate import reset_seed, reset_to_episode
    from legmanip.tasks import episodes

    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy"))
    drawn = episodes(env.task, 3, 5, object_names=env._object_names())
    obs, info, episode = reset_to_episode(env, 5, 2)
    assert episode == drawn[2]
    again, _ = env.reset(seed=reset_seed(5, 2), options={"episode": drawn[2]})
    for key in obs:
        np.testing.assert_array_equal(obs[key], again[key])
    with pytest.raises(ValueError, match="episode index must be >= 0"):
        reset_to_episode(env, 5, -1)
    env.close()


def test_a_snapshot_steps_as_its_env_would_and_leaves_the_env_as_it_was():
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="full"))
    obs, _ = env.reset(seed=0)
    back = _back_centre_index(obs["object_points"])
    first = pcpolicy.spaces.encode_action(pcpolicy.Action(leg="FL", point_index=back, motion=np.array([0.5, 0, 0])),
                                          ("FL",))
    obs, *_ = env.step(first)  # mid-episode: the controller, MPC and the box all carry state now
    twin = env.snapshot()
    push = pcpolicy.spaces.encode_action(
        pcpolicy.Action(leg="FL", point_index=_back_centre_index(obs["object_points"]), motion=np.array([0.4, 0, 0])),
        ("FL",))
    ours, theirs = env.step(push), twin.step(push)
    for key in ours[0]:
        np.testing.assert_array_equal(ours[0][key], theirs[0][key])
    assert ours[1:4] == theirs[1:4] and ours[4]["mean_flow_m"] == theirs[4]["mean_flow_m"]
    np.testing.assert_array_equal(env.scene.object_pose(), twin.scene.object_pose())
    # Stepping the copy on (another push forward) leaves the env where it was.
    pose, steps = env.scene.object_pose(), env._steps
    twin.step(pcpolicy.spaces.encode_action(pcpolicy.Action(
        leg="FL", point_index=_back_centre_index(theirs[0]["object_points"]), motion=np.array([0.6, 0, 0])), ("FL",)))
    assert not np.allclose(twin.scene.object_pose(), pose, atol=1e-3)
    np.testing.assert_array_equal(env.scene.object_pose(), pose)
    assert env._steps == steps and twin._steps == steps + 1
    twin.close()
    env.close()
    pybullet = LegManipEnv(EnvConfig(task="box-push-fixed", sim="pybullet", fidelity="proxy"))
    pybullet.reset(seed=0)
    with pytest.raises(TypeError, match="PybulletSimulator cannot be copied"):
        pybullet.snapshot()
    pybullet.close()
