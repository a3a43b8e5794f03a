"""Tasks draw the paper's episodes deterministically; goal flow and success follow the paper's definitions."""

from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pytest

from legmanip import report
from legmanip.flow import box_surface_points, goal_flow, mean_flow, relative_goal_transform
from legmanip.geometry import invert, make_transform, matrix_to_quat, quat_to_matrix, rotation_about_axis
from legmanip.tasks import TASK_NAMES, episodes, flip_rest_height, task_config


@pytest.mark.parametrize("name", [n for n in TASK_NAMES if n.startswith("box")])
def test_box_tasks_draw_within_the_paper_ranges(name):
    config = task_config(name)
    drawn = episodes(config, 50, seed=3)
    for ep in drawn:
        length, width, height = ep.obj.size
        assert 0.05 <= length <= 0.10 and 0.05 <= width <= 0.10 and 0.04 <= height <= 0.08
        dx, dy = ep.goal_offset_base
        if config.goal == "fixed":
            assert (dx, dy) == (0.15, 0.0)
        else:
            assert 0.10 <= dx <= 0.20 and -0.05 <= dy <= 0.05
        assert abs(ep.flip_rad) == (np.pi / 2 if config.flip else 0.0)
    if config.flip:
        assert {np.sign(ep.flip_rad) for ep in drawn} == {-1.0, 1.0}


def test_same_seed_same_episodes_and_different_seed_differs():
    config = task_config("box-push-random")
    assert episodes(config, 5, seed=7) == episodes(config, 5, seed=7)
    assert episodes(config, 5, seed=7) != episodes(config, 5, seed=8)
    # Episode i depends only on (seed, i): a longer run starts with the same episodes.
    assert episodes(config, 3, seed=7) == episodes(config, 6, seed=7)[:3]


def test_multi_tasks_need_and_use_object_names():
    config = task_config("multi-push-fixed")
    with pytest.raises(ValueError, match="object_names"):
        episodes(config, 1, seed=0)
    names = ("a", "b", "c")
    assert {ep.obj.name for ep in episodes(config, 30, seed=0, object_names=names)} == set(names)


def test_unknown_task_is_named_in_the_error():
    with pytest.raises(ValueError, match="box-push-sideways"):
        task_config("box-push-sideways")


def test_goal_pose_moves_by_the_offset_in_the_robot_frame():
    ep = episodes(task_config("box-push-fixed"), 1, seed=0)[0]
    start = make_transform(rotation_about_axis("z", 0.2), np.array([0.4, 0.1, 0.03]))
    goal = ep.goal_pose(start)
    yaw = ep.robot_base_xy_yaw[2]
    expected = rotation_about_axis("z", yaw) @ np.array([0.15, 0.0, 0.0])
    np.testing.assert_allclose(goal[:3, 3] - start[:3, 3], expected, atol=1e-12)
    np.testing.assert_allclose(goal[:3, :3], start[:3, :3])


def test_flip_goal_turns_the_box_on_its_side():
    ep = next(e for e in episodes(task_config("box-flip-push"), 10, seed=1) if e.flip_rad > 0)
    start = make_transform(translation=np.array([0.4, 0.1, ep.obj.size[2] / 2]))
    goal = ep.goal_pose(start, rest_height_after_flip=flip_rest_height(ep.obj.size))
    box_up_axis_in_world = goal[:3, :3] @ np.array([0.0, 0.0, 1.0])
    assert abs(box_up_axis_in_world[2]) < 0.1  # the box's top now faces sideways
    assert goal[2, 3] == pytest.approx(ep.obj.size[1] / 2)
    with pytest.raises(ValueError, match="resting height"):
        ep.goal_pose(start)


def test_goal_flow_is_zero_at_the_goal_and_equals_the_offset_for_a_translation():
    points = box_surface_points((0.08, 0.06, 0.05), n=200)
    pose = make_transform(rotation_about_axis("z", 0.3), np.array([0.4, 0.1, 0.025]))
    assert mean_flow(points, pose, pose) == 0.0
    goal = pose.copy()
    goal[:3, 3] += [0.15, 0.0, 0.0]
    assert mean_flow(points, pose, goal) == pytest.approx(0.15)
    world_points = points @ pose[:3, :3].T + pose[:3, 3]
    flow = goal_flow(world_points, relative_goal_transform(pose, goal))
    np.testing.assert_allclose(flow, np.tile([0.15, 0.0, 0.0], (200, 1)), atol=1e-12)


def test_goal_flow_rejects_bad_input():
    with pytest.raises(ValueError, match="shape"):
        goal_flow(np.zeros((5, 2)), np.eye(4))
    bad = np.zeros((5, 3))
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        goal_flow(bad, np.eye(4))


def test_quaternion_round_trip_and_inverse():
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        q = q if q[0] >= 0 else -q
        np.testing.assert_allclose(matrix_to_quat(quat_to_matrix(q)), q, atol=1e-9)
        T = make_transform(quat_to_matrix(q), rng.normal(size=3))
        np.testing.assert_allclose(T @ invert(T), np.eye(4), atol=1e-12)


def test_wilson_interval_brackets_the_rate():
    lo, hi = report.wilson_interval(38, 40)
    assert lo < 0.95 < hi and 0 <= lo and hi <= 1
    assert report.wilson_interval(0, 10)[0] == 0.0
    assert report.wilson_interval(10, 10)[1] == pytest.approx(1.0)
    with pytest.raises(ValueError):
        report.wilson_interval(0, 0)


def test_report_writes_table_and_plot(tmp_path):
    for name, method, rate, filtered in (("ours", "ours", 0.9, True), ("flow", "flow", 0.3, True),
                                         ("ours_raw", "ours", 0.6, False)):
        lo, hi = report.wilson_interval(int(rate * 40), 40)
        (tmp_path / f"{name}.json").write_text(json.dumps({
            "task": "box-push-random", "method": method, "sim": "mujoco", "fidelity": "full", "episodes": 40,
            "success_rate": rate, "ci95": [lo, hi], "mean_final_flow_m": 0.02, "mean_steps": 4.0,
            "falls": 0, "unreachable": 1, "reach_filter": filtered}))
    out = tmp_path / "out"
    assert report.main([str(tmp_path), "--out", str(out), "--no-walking"]) == 0  # rows that held their place
    table = (out / "report.md").read_text()
    assert "| box-push-random | mujoco | full | ours | 40 | 90.0 %" in table
    assert "| ours (no reach filter) | 40 | 60.0 %" in table
    assert table.index("| ours |") < table.index("| ours (no reach filter) |") < table.index("| flow |")
    assert (out / "success_rates.png").stat().st_size > 1000
    # the plot's bar for ours is the row behind the reachability filter, and the report names it
    assert "| box-push-random | mujoco | ours | ours | 90.0 % |" in table


def test_the_plot_shows_the_shipped_policy_and_baselines_acting_like_it(tmp_path, monkeypatch):
    history = {"files": {"t__ours": [{"sha256": "1" * 64, "legmanip": "0.1.0"},
                                     {"sha256": "2" * 64, "legmanip": "0.1.5"}]}}
    (tmp_path / "history.json").write_text(json.dumps(history))
    monkeypatch.setattr(report, "HISTORY_PATH", tmp_path / "history.json")
    base = {"task": "box-push-random", "sim": "mujoco", "fidelity": "full", "episodes": 40, "reach_filter": True}
    standoff = {"contact_standoff_m": 0.023}
    rows = [
        base | {"method": "ours", "success_rate": 0.9, "bundled_checkpoint": "t__ours.pt",
                "checkpoint_sha256": "1" * 64, "versions": {"legmanip": "0.1.9"}},  # an earlier file, newer run
        base | {"method": "ours", "success_rate": 0.8, "bundled_checkpoint": "t__ours.pt",
                "checkpoint_sha256": "2" * 64, "executor_overrides": standoff, "versions": {"legmanip": "0.1.6"}},
        base | {"method": "ours", "success_rate": 0.95, "checkpoint": "runs/x/policy.pt"},
        base | {"method": "planning", "success_rate": 0.7, "versions": {"legmanip": "0.1.9"}},
        base | {"method": "planning", "success_rate": 0.85, "executor_overrides": standoff},
        base | {"method": "flow", "success_rate": 0.4},  # records no version: older than the next
        base | {"method": "flow", "success_rate": 0.5, "versions": {"legmanip": "0.1.3"}},
        base | {"method": "flow", "success_rate": 0.45, "versions": {"legmanip": "0.1.2"}},
        base | {"method": "ours", "success_rate": 0.2, "fidelity": "proxy"},  # not in the comparison
    ]
    chosen = report.plotted_rows(rows, walking=False)
    assert set(chosen) == {("box-push-random", "mujoco", m) for m in ("ours", "planning", "flow")}
    assert chosen["box-push-random", "mujoco", "ours"]["success_rate"] == 0.8  # the shipped file
    assert chosen["box-push-random", "mujoco", "planning"]["success_rate"] == 0.85  # under the same executor
    assert chosen["box-push-random", "mujoco", "flow"]["success_rate"] == 0.5  # the newest
    assert report.bar_plot(rows, tmp_path / "plot.png", walking=False).stat().st_size > 1000


def test_the_plot_legend_gives_each_method_its_colour_even_where_a_panel_lacks_its_bars(tmp_path, monkeypatch):
    import matplotlib.colors
    import matplotlib.figure

    base = {"task": "box-push-random", "fidelity": "full", "episodes": 40, "ci95": [0.5, 0.9], "reach_filter": True}
    rows = [base | {"method": method, "sim": "mujoco", "success_rate": 0.5} for method in report.COVERAGE_METHODS]
    rows.append(base | {"method": "ours", "sim": "pybullet", "success_rate": 0.7})  # the legend's panel: ours only
    saved = []
    original = matplotlib.figure.Figure.savefig
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig",
                        lambda self, *args, **kwargs: (saved.append(self), original(self, *args, **kwargs))[1])
    report.bar_plot(rows, tmp_path / "plot.png", walking=False)
    legend = saved[0].axes[-1].get_legend()
    assert [text.get_text() for text in legend.get_texts()] == list(report.COVERAGE_METHODS)
    colours = {matplotlib.colors.to_hex(handle.get_facecolor()) for handle in legend.legend_handles}
    assert len(colours) == len(report.COVERAGE_METHODS)
    bars = {matplotlib.colors.to_hex(patch.get_facecolor()) for patch in saved[0].axes[0].patches}
    assert bars == colours  # the first panel's bars, one colour per method, as the legend says


def test_report_tags_checkpoints_and_lateral_offsets(tmp_path):
    base = {"task": "box-push-random", "sim": "mujoco", "fidelity": "full", "episodes": 40,
            "mean_final_flow_m": 0.03, "falls": 0, "unreachable": 0, "reach_filter": True}
    runs = (("bundled", "ours", None, None, 0.85), ("left", "ours-left-leg", "runs/left/checkpoint/policy.pt",
            [-0.2, -0.1], 0.1), ("ours_right", "ours", None, [-0.2, -0.1], 0.6),
            ("tuned", "ours", "runs/mpr_ours_9600_policy.pt", None, 0.5))
    for name, method, checkpoint, offset, rate in runs:
        (tmp_path / f"{name}.json").write_text(json.dumps(base | {
            "method": method, "checkpoint": checkpoint, "lateral_offset_m": offset, "success_rate": rate,
            "ci95": report.wilson_interval(round(40 * rate), 40)}))
    table = report.markdown_table(report.load_results([tmp_path]))
    assert "| box-push-random | mujoco | full | ours | 40 | 85.0 %" in table
    assert table.splitlines()[2].endswith("| ≤ 0.1.3 |")  # no recorded versions: before legmanip 0.1.10
    assert report.controller_version(base | {"versions": {"legctl": "0.1.4"}}) == "0.1.4"
    assert "| box-push-random | mujoco | full | ours [mpr_ours_9600_policy] | 40 | 50.0 %" in table
    assert "| box-push-random (lateral -20 to -10 cm) | mujoco | full | ours-left-leg [left] | 40 | 10.0 %" in table
    assert "| box-push-random (lateral -20 to -10 cm) | mujoco | full | ours | 40 | 60.0 %" in table
    variant = base | {"method": "ours", "bundled_checkpoint": "box-push-random__ours__lateral.pt", "success_rate": 0.8}
    assert report.method_label(variant) == "ours [lateral]"
    shipped = report.bundled_history()["box-push-random__ours"][-1]["sha256"]
    assert report.method_label(base | {"method": "ours", "bundled_checkpoint": "box-push-random__ours.pt",
                                       "checkpoint_sha256": shipped}) == "ours"
    assert report.method_label(base | {"method": "planning", "executor_overrides": {"approach_clearance_m": 0.0}}) \
        == "planning (approach_clearance_m=0)"
    camera = base | {"method": "ours", "pose_source": "tracking:multi-rpmnet+icp"}
    assert report.method_label(camera) == "ours (pose: tracking:multi-rpmnet+icp)"
    assert report.method_label(base | {"method": "ours", "pose_source": "ground_truth"}) == "ours"
    changed = base | {"task_overrides": {"object_friction": 1.0, "box_height": [0.05, 0.1]}}
    assert report.task_label(changed) == "box-push-random (box_height=0.05,0.1, object_friction=1)"
    # Distinct checkpoints are distinct bars, not one overwriting the other.
    assert report.main([str(tmp_path), "--out", str(tmp_path / "out")]) == 0


def test_report_tags_a_row_of_a_bundled_name_that_now_holds_another_file(tmp_path, monkeypatch):
    # A bundled name can ship another policy in a later release: the row says which file it acted with.
    base = {"task": "box-push-random", "sim": "mujoco", "fidelity": "full", "episodes": 40, "success_rate": 0.5,
            "reach_filter": True}
    history = {"files": {"a__ours": [{"sha256": "1" * 64, "legmanip": "0.1.0"},
                                     {"sha256": "2" * 64, "legmanip": "0.1.2"},
                                     {"sha256": "3" * 64, "legmanip": "0.1.12"}],
                         "b__ours": [{"sha256": "2" * 64, "legmanip": "0.1.12"}]}}
    (tmp_path / "history.json").write_text(json.dumps(history))
    monkeypatch.setattr(report, "HISTORY_PATH", tmp_path / "history.json")
    bundled = base | {"method": "ours", "bundled_checkpoint": "a__ours.pt"}
    assert report.method_label(bundled | {"checkpoint_sha256": "3" * 64}) == "ours"
    earlier = "ours [a__ours of legmanip 0.1.2, now b__ours]"
    assert report.method_label(bundled | {"checkpoint_sha256": "2" * 64}) == earlier
    assert report.method_label(bundled | {"checkpoint_sha256": "9" * 64}) == "ours [a__ours (sha256 99999999)]"
    assert report.method_label(bundled | {"versions": {"legmanip": "0.1.11"}}) == earlier
    assert report.method_label(bundled | {"versions": {"legmanip": "0.1.12"}}) == "ours"
    assert report.method_label(bundled) == "ours [a__ours, file not recorded]"  # before 0.1.10: two files
    by_path = base | {"method": "ours", "checkpoint": "integration/src/legmanip/checkpoints/a__ours.pt"}
    assert report.method_label(by_path) == "ours [a__ours, file not recorded]"
    assert report.method_label(by_path | {"checkpoint_sha256": "3" * 64}) == "ours [a__ours]"
    assert report.method_label(base | {"method": "ours", "bundled_checkpoint": "b__ours.pt"}) == "ours"
    assert report.method_label(base | {"method": "ours", "checkpoint": "runs/x/a__ours.pt"}) == "ours [a__ours]"
    walked = base | {"method": "ours", "walk_closer": True}
    assert report.method_label(walked) == "ours (walks closer)"
    assert report.method_label(walked | {"walk_heading": "goal"}) == "ours (walks closer, facing the goal)"
    assert (report.method_label(walked | {"walk_heading": "goal", "recentre_m": 0.1})
            == "ours (walks closer, facing the goal, re-centring at 10 cm)")


def test_report_coverage_names_every_missing_cell_and_ignores_ablations_proxy_and_walks(tmp_path):
    base = {"task": "box-push-random", "method": "ours", "sim": "mujoco", "fidelity": "full", "episodes": 40,
            "mean_final_flow_m": 0.03, "falls": 0, "unreachable": 0, "reach_filter": True, "ci95": [0.7, 0.9]}
    rows = [base | {"success_rate": 0.85},
            base | {"success_rate": 0.55, "checkpoint": "runs/bpr_prior_7600_policy.pt"},
            base | {"success_rate": 0.6, "lateral_offset_m": [-0.2, -0.1], "task": "box-flip-push"},
            base | {"success_rate": 0.8, "fidelity": "proxy", "task": "multi-push-fixed"},
            base | {"success_rate": 0.2, "task": "box-flip-push", "task_overrides": {"object_friction": 0.7}},
            base | {"success_rate": 0.7, "task": "multi-push-fixed", "split": "test", "objects_dir": "my_meshes"},
            base | {"success_rate": 0.5, "pose_source": "registration:multi-rpmnet+icp"},
            base | {"success_rate": 0.9, "walk_closer": True}]
    multi_flow = base | {"method": "flow", "sim": "pybullet", "task": "multi-push-random", "ci95": [0.1, 0.95]}
    rows += [multi_flow | {"success_rate": 0.9, "split": "train"}, multi_flow | {"success_rate": 0.3, "split": "test"}]
    cells = report.coverage(rows, walking=False)
    assert len(cells) == 5 * 2 * 4
    assert [r["success_rate"] for r in cells["box-push-random", "mujoco", "ours"]] == [0.85, 0.55]
    assert cells["box-flip-push", "mujoco", "ours"] == [] and cells["multi-push-fixed", "mujoco", "ours"] == []
    table = report.coverage_table(rows, walking=False)
    assert ("| box-push-random | mujoco | 85.0 %; 55.0 % [bpr_prior_7600_policy] | missing | missing | missing |"
            in table)
    assert "| multi-push-random | pybullet | missing | missing | 30.0 % | missing |" in table
    flip_planning = base | {"method": "planning", "task": "box-flip-push", "success_rate": 0.275,
                            "versions": {"legctl": "0.1.4"}}
    assert "| box-flip-push | mujoco | missing | missing | missing | 27.5 % (legctl 0.1.4) |" in report.coverage_table(
        [flip_planning], walking=False)
    assert "Missing cells: 38 of 40:" in table
    assert "- box-flip-push, mujoco, ours" in table and "- box-push-random, mujoco, flow" in table
    assert "- multi-push-random, pybullet, flow" not in table
    # the walking comparison keeps the rows that walked closer, and only those
    walking = report.coverage(rows, walking=True)
    assert [r["success_rate"] for r in walking["box-push-random", "mujoco", "ours"]] == [0.9]
    assert sum(len(cell) for cell in walking.values()) == 1
    assert report.plotted_rows(rows, walking=True)["box-push-random", "mujoco", "ours"]["success_rate"] == 0.9
    assert report.plotted_rows(rows, walking=False)["box-push-random", "mujoco", "ours"]["success_rate"] == 0.85
    assert report.plotted_rows(rows)["box-push-random", "mujoco", "ours"]["success_rate"] == 0.9  # eval's default
    assert "Missing cells: 39 of 40:" in report.coverage_table(rows, walking=True)
    for number, row in enumerate(rows):
        (tmp_path / f"row{number}.json").write_text(json.dumps(row))
    assert report.main([str(tmp_path), "--out", str(tmp_path / "out")]) == 0  # walking: eval's default
    written = (tmp_path / "out" / "report.md").read_text()
    assert "## Coverage (full fidelity, rows that walk closer)" in written
    assert "| box-push-random | mujoco | 90.0 % (walks closer) | missing | missing | missing |" in written
    assert (tmp_path / "out" / "success_rates.png").is_file()
    assert report.main([str(tmp_path), "--out", str(tmp_path / "held"), "--no-walking"]) == 0
    written = (tmp_path / "held" / "report.md").read_text()
    assert "## Coverage (full fidelity, rows that hold their place)" in written
    assert ("| box-push-random | mujoco | 85.0 %; 55.0 % [bpr_prior_7600_policy] | missing | missing | missing |"
            in written)


def test_report_tallies_multi_object_results_by_object(tmp_path):
    base = {"task": "multi-push-fixed", "sim": "mujoco", "fidelity": "full", "split": "test", "episodes": 3,
            "mean_final_flow_m": 0.03, "falls": 0, "unreachable": 0, "reach_filter": True, "ci95": [0.1, 0.9]}

    def episodes(*outcomes):
        return [{"index": i, "object": name, "success": won, "final_flow_m": 0.02 if won else 0.06, "steps": 7}
                for i, (name, won) in enumerate(outcomes)]

    ours = base | {"method": "ours", "success_rate": 2 / 3,
                   "per_episode": episodes(("dome", True), ("blob067", False), ("dome", True))}
    flow = base | {"method": "flow", "success_rate": 1 / 3,
                   "per_episode": episodes(("dome", False), ("blob067", True), ("dome", False))}
    box = base | {"task": "box-push-random", "method": "ours", "success_rate": 1.0,
                  "per_episode": episodes(("box 5.0 x 6.0 x 4.0 cm", True))}
    assert report.per_object(ours) == {"dome": (2, 2), "blob067": (0, 1)}
    assert report.per_object(base | {"method": "planning"}) == {}  # results from before per-episode records
    tables = report.per_object_tables([flow, box, ours])
    assert "### multi-push-fixed (held-out objects), mujoco, full" in tables
    assert "| object | ours | flow | resting tip margin (cm) |" in tables  # methods in the table's order
    assert "| blob067 | 0/1 | 1/1 | 0.73 |" in tables and "| dome | 2/2 | 0/2 | 3.06 |" in tables
    assert "box 5.0" not in tables  # box tasks have no object set to break down
    # A result on another object directory gets its own table, and the multi set's margins do not apply to it.
    own = ours | {"objects_dir": "my_meshes", "per_episode": episodes(("dome", True))}
    tables = report.per_object_tables([ours, own])
    assert "### multi-push-fixed (objects: my_meshes) (held-out objects), mujoco, full" in tables
    assert "| dome | 2/2 | 3.06 |" in tables and "| dome | 1/1 | – |" in tables
    assert report.per_object_tables([box]) == ""


def test_task_settings_parse_to_typed_values_and_bad_ones_are_named():
    from legmanip.tasks import parse_task_overrides

    parsed = parse_task_overrides(["object_friction=1", "box_width=0.04,0.08", "max_steps=5", "object_xy=0.3,-0.1"])
    assert parsed == (("object_friction", 1.0), ("box_width", (0.04, 0.08)), ("max_steps", 5),
                      ("object_xy", (0.3, -0.1)))
    config = task_config("box-push-random", **dict(parsed))
    assert config.object_friction == 1.0 and config.box_width == (0.04, 0.08) and config.max_steps == 5
    for bad, message in (("object_friction=-0.1", ">= 0"), ("box_width=0.08,0.04", "LO <= HI"),
                         ("box_width=0,0.04", "> 0"), ("max_steps=2.5", "max_steps=2.5"),
                         ("object_friction=inf", "finite"), ("flip=True", "NAME one of"),
                         ("objects_dir=x", "--objects"), ("object_friction", "NAME=VALUE")):
        with pytest.raises(ValueError, match=re.escape(message)):
            parse_task_overrides([bad])
    with pytest.raises(ValueError, match="twice"):
        parse_task_overrides(["object_friction=1", "object_friction=0.5"])


def test_residual_tilt_is_zero_for_turns_about_the_vertical_and_ninety_for_a_flip():
    from legmanip.flow import residual_tilt_deg

    points = box_surface_points((0.08, 0.06, 0.05), n=400, seed=1)
    yawed = make_transform(rotation_about_axis("z", 0.7), np.array([0.15, -0.04, 0.0]))
    flipped = make_transform(rotation_about_axis("x", np.pi / 2), np.array([0.12, 0.03, 0.01]))
    tilted = make_transform(rotation_about_axis("y", np.radians(25.0)), np.zeros(3))
    assert residual_tilt_deg(points, goal_flow(points, yawed)) == pytest.approx(0.0, abs=1e-6)
    assert residual_tilt_deg(points, goal_flow(points, flipped)) == pytest.approx(90.0, abs=1e-6)
    assert residual_tilt_deg(points, goal_flow(points, tilted)) == pytest.approx(25.0, abs=1e-6)
    with pytest.raises(ValueError, match="same shape"):
        residual_tilt_deg(points, goal_flow(points, yawed)[:10])
    with pytest.raises(ValueError, match="non-finite"):
        residual_tilt_deg(points, np.full_like(points, np.nan))


def test_mesh_height_scale_squashes_the_drawn_meshes_and_leaves_other_episodes_as_they_were():
    from legmanip.evaluate import object_label
    from legmanip.scene import object_set_names, scene_object
    from legmanip.tasks import parse_task_overrides, with_overrides

    config = task_config("multi-push-random")
    names = object_set_names(config)
    plain = episodes(config, 6, seed=4, object_names=names)
    # the default range draws nothing: the same episodes as a config that never heard of the field
    assert episodes(with_overrides(config, mesh_height_scale=(1.0, 1.0)), 6, seed=4, object_names=names) == plain
    assert all(ep.obj.height_scale == 1.0 for ep in plain)
    squashed = episodes(with_overrides(config, mesh_height_scale=(0.5, 0.5)), 6, seed=4, object_names=names)
    for before, after in zip(plain, squashed, strict=True):
        assert after.obj.name == before.obj.name and after.obj.height_scale == 0.5
        original, low = scene_object(before, config).vertex_array, scene_object(after, config).vertex_array
        np.testing.assert_allclose(low[:, :2], original[:, :2])
        np.testing.assert_allclose(np.ptp(low[:, 2]), 0.5 * np.ptp(original[:, 2]))
        assert object_label(after.obj) == f"{after.obj.name} (height x0.50)"
        assert object_label(before.obj) == before.obj.name
    drawn = episodes(with_overrides(config, mesh_height_scale=(0.4, 1.0)), 20, seed=4, object_names=names)
    scales = [ep.obj.height_scale for ep in drawn]
    assert all(0.4 <= s <= 1.0 for s in scales) and len(set(scales)) == 20
    assert parse_task_overrides(["mesh_height_scale=0.5,1"]) == (("mesh_height_scale", (0.5, 1.0)),)
    for bad, message in (("mesh_height_scale=0,1", "> 0"), ("mesh_height_scale=1,0.5", "LO <= HI")):
        with pytest.raises(ValueError, match=re.escape(message)):
            parse_task_overrides([bad])
    for bad_scale in (float("nan"), 0.0, -0.5):
        with pytest.raises(ValueError, match="height_scale must be a positive number"):
            dataclasses.replace(squashed[0].obj, height_scale=bad_scale)
    with pytest.raises(ValueError, match="kind must be"):
        dataclasses.replace(squashed[0].obj, kind="sphere")
