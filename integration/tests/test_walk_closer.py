"""Walking closer in the short tasks: the pose estimate it walks by, the walk itself at full fidelity, and the
evaluation loop's use of it."""

from __future__ import annotations

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

import pcpolicy  # noqa: E402
from legmanip.env import EnvConfig, LegManipEnv  # noqa: E402
from legmanip.evaluate import (  # noqa: E402
    WALKING_PUSH_REACH_M,
    acting_mode,
    reachable_now,
    recentring,
    run_episodes,
    should_walk,
)
from legmanip.executor import walk_to  # noqa: E402
from legmanip.geometry import invert  # noqa: E402


@pytest.fixture
def proxy_env():
    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy"))
    env.reset(seed=3)
    yield env
    env.close()


def test_the_ground_truth_pose_estimate_is_the_simulators_pose(proxy_env):
    assert np.allclose(proxy_env.object_pose_estimate(), proxy_env.scene.object_pose(), atol=1e-9)


def test_the_proxy_cannot_walk(proxy_env):
    with pytest.raises(ValueError, match="full-fidelity"):
        proxy_env.walk_closer()
    with pytest.raises(ValueError, match="proxy cannot walk"):
        walk_to(proxy_env.scene, (0.0, 0.0, 0.0))


def test_walk_to_refuses_a_target_that_is_not_finite():
    full = LegManipEnv(EnvConfig(task="box-push-random", fidelity="full"))
    full.reset(seed=0)
    try:
        with pytest.raises(ValueError, match="three finite numbers"):
            walk_to(full.scene, (0.1, float("nan"), 0.0))
    finally:
        full.close()


def test_walk_closer_brings_a_box_out_of_reach_back_to_the_nominal_place_without_a_step():
    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="full", legs=("FL", "FR"), walk_heading="keep"),
                      render_mode="rgb_array")
    env.reset(seed=1)
    try:
        # Put the box 22 cm further ahead and 15 cm to the right (right of the trunk), out of either foot's reach
        pose = env.scene.object_pose()
        moved = pose.copy()
        moved[:3, 3] += env.scene.base_pose()[:3, :3] @ np.array([0.22, -0.15, 0.0])
        env.scene.sim.set_object_pose(env.scene.object_name, moved)
        env._observation = env._observe()
        push_ahead = np.array([[1.0, 0.0, 0.0]])
        nearest = int(np.argmin(env.observation.object_points[:, 0]))
        assert not any(env.reachable_actions(leg, np.array([nearest]), push_ahead)[0] for leg in ("FL", "FR"))
        steps_before = env._steps

        heading = env.scene.base_pose()[:3, :3]
        walk = env.walk_closer()

        assert not walk["fell"] and not walk["lost_sight"] and walk["fsm_state"] == "qp_stand"
        assert walk["heading"] == "kept" and walk["waypoints"] == 1
        assert np.allclose(env.scene.base_pose()[:3, :3], heading, atol=0.06)  # heading kept
        local = (invert(env.scene.base_pose()) @ env.scene.object_pose())[:3, 3]
        # the box was right of the trunk's axis after the move: the walk puts it ahead of FR
        assert local[:2] == pytest.approx([env.task.object_xy[0], -env.task.object_xy[1]], abs=0.04)
        assert env.scene.base_pose()[2, 3] > 0.2  # still standing
        assert env._steps == steps_before
        assert env._info(None)["walks"] == 1
        assert len(env.frames) >= 5 and env.frames[0].shape == (240, 320, 3)  # the demo's video shows the walk
        # the new observation is of the new place, and a contact is reachable again
        assert np.allclose(env.observation.object_points.mean(axis=0)[:2], local[:2], atol=0.06)
        nearest = int(np.argmin(env.observation.object_points[:, 0]))
        leg = "FR" if local[1] < 0 else "FL"
        assert env.reachable_actions(leg, np.array([nearest]), push_ahead * 0.3)[0]
    finally:
        env.close()


def test_the_eval_loop_walks_where_the_chosen_contact_is_out_of_reach_and_then_chooses_again(monkeypatch):
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="full"))
    policy = pcpolicy.PlanningPolicy(legs=env.config.legs, motion_scale=env.executor_config.motion_scale_m)
    refusals = iter([False])  # the first choice is refused once; then the controller's own answer
    real = env.reachable_actions

    def reachable(leg, points, motions, executor=None):
        answer = next(refusals, None)
        return np.array([answer]) if answer is not None else real(leg, points, motions, executor)

    monkeypatch.setattr(env, "reachable_actions", reachable)
    walked = []
    original_walk = env.walk_closer
    monkeypatch.setattr(env, "walk_closer", lambda: walked.append(original_walk()) or walked[-1])
    try:
        (outcome,) = run_episodes(env, policy, 1, seed=0, walk_closer=True)
        assert outcome.walks == 1 and len(walked) == 1 and not walked[0]["fell"]
        assert outcome.falls == 0 and outcome.steps >= 1
        (plain,) = run_episodes(env, policy, 1, seed=0)  # without the flag nothing walks
        assert plain.walks == 0
    finally:
        env.close()


def test_the_eval_loop_recentres_an_object_off_its_place_at_most_once_a_step(monkeypatch):
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="full"))
    policy = pcpolicy.PlanningPolicy(legs=env.config.legs, motion_scale=env.executor_config.motion_scale_m)
    monkeypatch.setattr(env, "object_off_place_m", lambda: 0.5)  # always far off its place
    try:
        (outcome,) = run_episodes(env, policy, 1, seed=0, walk_closer=True, recentre_m=0.1)
        assert outcome.falls == 0 and outcome.steps >= 1
        assert outcome.walks == outcome.steps  # one walk before each push, never two
    finally:
        env.close()


def test_reachable_now_accepts_a_near_contact_and_refuses_one_far_ahead(proxy_env):
    env = proxy_env
    nearest = int(np.argmin(env.observation.object_points[:, 0]))
    assert reachable_now(env, pcpolicy.Action(leg="FL", point_index=nearest, motion=np.array([0.3, 0.0, 0.0])))
    moved = env.scene.object_pose()
    moved[:3, 3] += env.scene.base_pose()[:3, :3] @ np.array([0.25, 0.0, 0.0])
    env.scene.sim.set_object_pose(env.scene.object_name, moved)
    env._observation = env._observe()
    nearest = int(np.argmin(env.observation.object_points[:, 0]))
    assert not reachable_now(env, pcpolicy.Action(leg="FL", point_index=nearest, motion=np.array([0.3, 0.0, 0.0])))


def test_the_default_acting_path_walks_at_full_fidelity_with_the_push_reach_test_and_never_at_proxy():
    assert acting_mode("full", None, ()) == (True, (("push_reach_m", WALKING_PUSH_REACH_M),))
    kept = (("contact_standoff_m", 0.023), ("push_reach_m", 0.02))
    assert acting_mode("full", None, kept) == (True, kept)  # a run's own push reach stands
    assert acting_mode("full", True, (("contact_standoff_m", 0.023),)) == (
        True, (("contact_standoff_m", 0.023), ("push_reach_m", WALKING_PUSH_REACH_M)))
    assert acting_mode("full", False, kept[:1]) == (False, kept[:1])  # --no-walk-closer: as before 0.1.41
    assert acting_mode("proxy", None, ()) == (False, ())
    assert acting_mode("proxy", False, ()) == (False, ())
    with pytest.raises(ValueError, match="needs --fidelity full"):
        acting_mode("proxy", True, ())
    with pytest.raises(ValueError, match="unknown fidelity"):
        acting_mode("fast", None, ())


def test_eval_records_its_acting_mode_and_refuses_walking_at_proxy_fidelity(tmp_path):
    import json

    from legmanip import evaluate

    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--fidelity", "proxy", "--episodes",
                          "1", "--json", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["walk_closer"] is False and "push_reach_m" not in (result["executor_overrides"] or {})
    assert result["executor"]["push_reach_m"] == 0.0
    assert result["walk_heading"] is None and result["recentre_m"] is None  # nothing walked
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--fidelity", "proxy", "--walk-closer"])
    with pytest.raises(SystemExit):  # a heading for walks that never come
        evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--fidelity", "proxy",
                       "--walk-heading", "goal"])


def test_an_unknown_walk_heading_is_refused():
    with pytest.raises(ValueError, match="unknown walk_heading"):
        EnvConfig(walk_heading="sideways")


def test_a_walk_round_an_object_past_its_goal_ends_with_the_goal_ahead_of_it():
    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="full", legs=("FL", "FR")))
    env.reset(seed=2)
    try:
        # Put the box 25 cm past its goal along the trunk's axis: out of reach, its goal behind it
        base = env.scene.base_pose()
        goal_local = (invert(base) @ env.scene.goal_pose)[:3, 3]
        moved = env.scene.object_pose()
        moved[:2, 3] = (base @ np.append(goal_local + np.array([0.25, 0.0, 0.0]), 1.0))[:2]
        env.scene.sim.set_object_pose(env.scene.object_name, moved)
        env._observation = env._observe()

        walk = env.walk_closer()

        assert walk["heading"] == "round" and walk["waypoints"] >= 4
        assert not walk["fell"] and not walk["lost_sight"] and walk["fsm_state"] == "qp_stand"
        after = env.scene.base_pose()
        assert after[2, 3] > 0.2  # still standing
        object_local = (invert(after) @ env.scene.object_pose())[:3, 3]
        goal_local = (invert(after) @ env.scene.goal_pose)[:3, 3]
        # the box at a front foot's nominal place, its goal ahead of it now, as at an episode's start
        assert abs(object_local[0] - env.task.object_xy[0]) < 0.04
        assert abs(abs(object_local[1]) - env.task.object_xy[1]) < 0.04
        assert goal_local[0] - object_local[0] > 0.2 and abs(goal_local[1] - object_local[1]) < 0.04
    finally:
        env.close()


def test_the_object_off_place_distance_is_small_at_the_start_and_grows_as_the_object_moves(proxy_env):
    env = proxy_env
    assert env.object_off_place_m() < 0.05  # the start's jitter and the robot's small offsets
    moved = env.scene.object_pose()
    moved[:3, 3] += env.scene.base_pose()[:3, :3] @ np.array([0.10, 0.0, 0.0])
    before = env.object_off_place_m()
    env.scene.sim.set_object_pose(env.scene.object_name, moved)
    env._observation = env._observe()
    assert env.object_off_place_m() == pytest.approx(0.10, abs=before + 1e-6)


def test_should_walk_recentres_an_object_off_its_place_only_when_asked(proxy_env, monkeypatch):
    env = proxy_env
    monkeypatch.setattr(env, "reachable_actions", lambda leg, points, motions, executor=None: np.array([True]))
    action = pcpolicy.Action(leg="FL", point_index=0, motion=np.array([0.3, 0.0, 0.0]))
    assert not should_walk(env, action) and not should_walk(env, action, recentre_m=0.06)
    moved = env.scene.object_pose()
    moved[:3, 3] += env.scene.base_pose()[:3, :3] @ np.array([0.09, 0.0, 0.0])
    env.scene.sim.set_object_pose(env.scene.object_name, moved)
    env._observation = env._observe()
    assert should_walk(env, action, recentre_m=0.06)
    assert not should_walk(env, action)  # reachable, and no re-centring asked for
    assert not should_walk(env, action, recentre_m=0.2)


def test_recentring_is_on_where_a_run_walks_off_at_zero_and_refused_where_nothing_walks(proxy_env):
    assert recentring(True, None) is None and recentring(True, None, 0.1) == 0.1  # a bundled policy's default
    assert recentring(False, None, 0.1) is None  # nothing walks
    assert recentring(True, 0.0, 0.1) is None and recentring(False, 0.0) is None  # 0: walk only out of reach
    assert recentring(True, 0.06) == 0.06
    for walks, bad, match in ((False, 0.06, "does not walk"), (True, -0.1, ">= 0"), (True, float("nan"), ">= 0")):
        with pytest.raises(ValueError, match=match):
            recentring(walks, bad)
    policy = pcpolicy.PlanningPolicy(legs=proxy_env.config.legs, motion_scale=proxy_env.executor_config.motion_scale_m)
    with pytest.raises(ValueError, match="recentre_m needs walk_closer"):
        run_episodes(proxy_env, policy, 1, seed=0, recentre_m=0.06)
    from legmanip import demo, evaluate

    for bad in (["--fidelity", "proxy", "--recentre-m", "0.06"], ["--recentre-m", "-1"], ["--recentre-m", "nan"],
                ["--no-walk-closer", "--recentre-m", "0.06"]):
        with pytest.raises(SystemExit):
            evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--episodes", "1", *bad])
        with pytest.raises(SystemExit):
            demo.main(bad)
    with pytest.raises(SystemExit):  # a heading for walks that never come
        demo.main(["--fidelity", "proxy", "--walk-heading", "keep"])


def test_walking_settings_resolve_the_flags_eval_and_the_demo_share():
    import argparse

    from legmanip.evaluate import CHECKPOINT_DIR, add_walking_arguments, walking_settings

    parser = argparse.ArgumentParser()
    parser.add_argument("--fidelity", default="full")
    add_walking_arguments(parser)
    flip = CHECKPOINT_DIR / "box-flip-push__ours.pt"

    def settings(*flags, bundled=flip):
        return walking_settings(parser, parser.parse_args(list(flags)), (), bundled)

    assert settings() == (True, (("push_reach_m", WALKING_PUSH_REACH_M),), "goal", 0.1)  # the flip record's 0.10
    assert settings(bundled=CHECKPOINT_DIR / "box-push-random__ours.pt")[3] is None
    assert settings("--recentre-m", "0")[3] is None and settings("--recentre-m", "0.07")[3] == 0.07
    assert settings("--walk-heading", "keep")[2] == "keep"
    assert settings("--fidelity", "proxy") == (False, (), "goal", None)
    for bad in (["--fidelity", "proxy", "--walk-closer"], ["--no-walk-closer", "--walk-heading", "goal"],
                ["--no-walk-closer", "--recentre-m", "0.1"], ["--recentre-m", "-0.1"]):
        with pytest.raises(SystemExit):
            settings(*bad)


def test_choose_or_walk_recentres_before_the_policy_chooses(proxy_env, monkeypatch):
    from legmanip.evaluate import choose_or_walk

    env = proxy_env
    chosen = pcpolicy.Action(leg="FL", point_index=0, motion=np.array([0.3, 0.0, 0.0]))

    class CountingPolicy:
        calls = 0

        def act(self, observation):
            CountingPolicy.calls += 1
            return chosen

    policy, observation = CountingPolicy(), env.observation
    monkeypatch.setattr(env, "walk_closer", lambda: {"fell": False, "lost_sight": False})
    monkeypatch.setattr(env, "reachable_actions", lambda leg, points, motions, executor=None: np.array([True]))
    monkeypatch.setattr(env, "object_off_place_m", lambda: 0.2)
    action, walk = choose_or_walk(env, policy, observation, True, recentre_m=0.1)
    assert action is None and walk == {"fell": False, "lost_sight": False} and CountingPolicy.calls == 0
    assert choose_or_walk(env, policy, observation, False, recentre_m=0.1) == (chosen, None)  # no walk allowed now
    assert choose_or_walk(env, policy, observation, True) == (chosen, None)  # reachable, no re-centring asked for
    monkeypatch.setattr(env, "reachable_actions", lambda leg, points, motions, executor=None: np.array([False]))
    assert choose_or_walk(env, policy, observation, True)[1] is not None  # out of reach: walk after choosing
    assert CountingPolicy.calls == 3
