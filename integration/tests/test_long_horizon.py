"""Long-horizon pushing: sub-goals, walk targets, and closed-loop runs at full fidelity in MuJoCo."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from legmanip.geometry import planar_transform  # noqa: E402
from legmanip.long_horizon import (  # noqa: E402
    LongPushConfig,
    LongPushOutcome,
    approach_pose,
    goal_line_errors,
    main,
    make_policy,
    run_long_push,
    subgoal_pose,
    summarise,
)


def test_subgoal_is_at_most_one_step_toward_the_goal_in_the_goal_orientation():
    start = planar_transform(0.4, 0.1, 0.3, 0.03)
    goal = planar_transform(1.4, 0.0, 0.0, 0.03)
    sub = subgoal_pose(start, goal, 0.10)
    step = sub[:2, 3] - start[:2, 3]
    assert np.linalg.norm(step) == pytest.approx(0.10)
    direction = (goal[:2, 3] - start[:2, 3]) / np.linalg.norm(goal[:2, 3] - start[:2, 3])
    assert np.allclose(step / 0.10, direction)
    assert np.allclose(sub[:3, :3], goal[:3, :3])  # the final goal's orientation, not the current one
    near = planar_transform(1.35, 0.01, 0.0, 0.03)
    assert np.allclose(subgoal_pose(near, goal, 0.10), goal)  # within one step: the final goal itself


def test_approach_pose_puts_the_object_in_front_of_the_left_foot_facing_the_goal():
    obj = planar_transform(0.8, 0.2, 0.0, 0.03)
    goal = planar_transform(1.8, 0.2, 0.0, 0.03)
    x, y, yaw = approach_pose(obj, goal, 0.0, (0.36, 0.11))
    assert (x, y, yaw) == pytest.approx((0.44, 0.09, 0.0))
    diagonal_goal = planar_transform(1.8, 1.2, 0.0, 0.03)
    x, y, yaw = approach_pose(obj, diagonal_goal, 0.0, (0.36, 0.11))
    assert yaw == pytest.approx(np.pi / 4)
    base = planar_transform(x, y, yaw)
    local = np.linalg.inv(base) @ obj
    assert local[:2, 3] == pytest.approx([0.36, 0.11])


def test_goal_line_errors_split_along_and_across_the_line():
    goal = planar_transform(1.0, 0.0, 0.0)
    obj = planar_transform(0.7, -0.05, 0.0)
    assert goal_line_errors(obj, goal, 0.0) == pytest.approx((0.3, 0.05))
    assert goal_line_errors(obj, goal, np.pi / 2) == pytest.approx((0.05, -0.3))


def test_summary_gives_mean_and_sample_std_over_episodes():
    def outcome(i, steps, y_error, success=True):
        return LongPushOutcome(index=i, success=success, steps=steps, walks=steps - 1, falls=0, unreachable=1,
                               final_flow_m=0.02, final_y_error_m=y_error, final_x_error_m=0.0,
                               start_distance_m=1.0, reason="success", sim_time_s=60.0, wall_s=50.0)

    report = summarise([outcome(0, 12, 0.05), outcome(1, 14, 0.09, success=False)], distance_m=1.0)
    assert report["steps"] == 13 and report["steps_std"] == pytest.approx(np.sqrt(2))
    assert report["final_y_error_m"] == pytest.approx(0.07) and report["final_y_error_std_m"] == pytest.approx(
        np.sqrt(2) * 0.02)
    assert report["success"] is False and report["success_rate"] == 0.5 and report["unreachable"] == 2
    assert report["episodes"] == 2 and len(report["per_episode"]) == 2
    with pytest.raises(ValueError):
        summarise([])


@pytest.mark.parametrize("bad", [dict(distance_m=-1.0), dict(distance_m=float("nan")), dict(box_size=(0.08, 0.0, 0.06)),
                                 dict(subgoal_step_m=0.5), dict(max_steps=0), dict(sim="gazebo")])
def test_bad_configuration_is_refused(bad):
    with pytest.raises(ValueError):
        LongPushConfig(**bad)


def test_unknown_method_or_missing_checkpoint_is_refused():
    with pytest.raises(ValueError, match="unknown method"):
        make_policy("teleop", None, 0.12)
    with pytest.raises(FileNotFoundError):
        make_policy("ours", "/nonexistent/policy.pt", 0.12)


def test_learned_policy_checkpoint_drives_the_loop(tmp_path, capsys):
    """The --checkpoint path: a (here untrained) two-leg pcpolicy.Policy acts through the full FSM."""
    import pcpolicy

    path = pcpolicy.Policy.create(pcpolicy.HybridTD3Config(legs=("FL", "FR")), seed=0).save(tmp_path / "p.pt")
    argv = ["--distance", "0.25", "--max-steps", "1", "--method", "ours", "--checkpoint", str(path), "--json"]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["steps"] == 1 and report["method"] == "ours:p.pt"
    assert report["per_episode"][0]["reason"].startswith("step cap")
    assert report["falls"] == 0


def test_short_long_push_walks_and_brings_the_box_much_closer():
    """0.25 m is beyond one push's reach: the robot must push, walk up to the box, and push again."""
    config = LongPushConfig(distance_m=0.25, max_steps=4)
    policy = make_policy("planning", None, config.executor.motion_scale_m)
    (outcome,) = run_long_push(config, policy, episodes=1, seed=3)
    assert outcome.start_distance_m == pytest.approx(0.25, abs=1e-3)
    assert outcome.falls == 0, outcome.reason
    assert outcome.walks >= 1  # the first push moves the box out of the leg's reach
    assert outcome.final_flow_m < 0.4 * outcome.start_distance_m, outcome.summary(with_log=True)
    assert outcome.final_y_error_m < 0.05
    walks = [record for record in outcome.log if record.kind == "walk"]
    for walk in walks:  # every walk ended with the box back in front of the FL foot
        assert walk.detail["event"] == "done", walk.detail
        assert walk.detail["fsm_state"] == "qp_stand", walk.detail
        assert walk.detail["object_base_xy"] == pytest.approx([0.36, 0.11], abs=0.04), walk.detail
    pushes = [record for record in outcome.log if record.kind == "push"]
    assert len(pushes) == outcome.steps
    assert max(push.detail["moved_m"] for push in pushes) > 0.05  # pushes really move the box
    report = summarise([outcome], distance_m=0.25)
    json.dumps(report)
    assert report["steps"] == outcome.steps and report["walks"] == outcome.walks


@pytest.mark.slow
def test_one_metre_push_reaches_the_goal_within_twenty_steps(capsys):
    """The paper's long-horizon experiment (Table 1): 1 m straight ahead, fail beyond 20 steps."""
    assert main(["--distance", "1.0", "--episodes", "1", "--seed", "0", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["falls"] == 0
    assert report["success"], report
    assert report["steps"] <= 20
    assert report["walks"] >= 5  # 1 m is many leg reaches: the robot walked between pushes
    assert report["final_y_error_m"] < 0.20
    assert report["final_flow_m"] < 0.03


def test_a_bundled_learned_policy_pushes_with_the_executor_settings_its_record_names(tmp_path, monkeypatch):
    from legmanip import evaluate
    from legmanip.executor import ExecutorConfig
    from legmanip.long_horizon import bundled_policy_executor

    assert bundled_policy_executor("planning", "box-push-random", None) == ExecutorConfig()
    assert bundled_policy_executor("ours", "box-push-random", "my_policy.pt") == ExecutorConfig()
    executor, _ = evaluate.bundled_acting_settings(evaluate.bundled_checkpoint("box-push-random", "ours"))
    assert bundled_policy_executor("ours", "box-push-random", None) == ExecutorConfig(**dict(executor))
    # a bundled policy that acts under the tip shield is refused, naming why
    shielded = tmp_path / "box-push-random__ours.pt"
    shielded.with_suffix(".json").write_text(json.dumps({"acts_with": {"tip_shield": True}}))
    monkeypatch.setattr(evaluate, "bundled_checkpoint", lambda task, method, variant=None: shielded)
    with pytest.raises(ValueError, match="tip shield"):
        bundled_policy_executor("ours", "box-push-random", None)
