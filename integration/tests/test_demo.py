"""`legmanip demo`: one episode that writes its GIF, its critic-map figure and its summary."""

import json

import pytest

from legmanip import demo
from legmanip.evaluate import bundled_acting_settings, bundled_checkpoint


def _run(tmp_path, capsys, *args):
    assert demo.main(["--fidelity", "proxy", "--out", str(tmp_path), "--json", *args]) == 0
    return json.loads(capsys.readouterr().out.strip().splitlines()[-1])


def test_demo_writes_its_video_figure_and_summary(tmp_path, capsys):
    summary = _run(tmp_path, capsys)
    assert summary["task"] == "box-push-random" and summary["method"] == "ours" and summary["reach_filter"]
    assert summary["seed"] == 0 and summary["episode"] == 0  # the first episode of `legmanip eval --seed 0`
    assert 1 <= summary["steps"] <= 7 and summary["final_flow_m"] == summary["flow_per_step_m"][-1]
    # the summary rounds the flow to 0.1 mm: a flow that close to the 3 cm threshold could round across it
    if abs(summary["final_flow_m"] - 0.03) > 5e-5:
        assert summary["success"] == (summary["final_flow_m"] < 0.03)
    for name in ("demo.gif", "critic_map.png"):
        assert (tmp_path / name).stat().st_size > 1000 and str(tmp_path / name) in summary["artifacts"]
    assert json.loads((tmp_path / "demo.json").read_text()) == summary


@pytest.mark.slow
def test_demo_acts_with_what_the_bundled_policy_was_measured_with(tmp_path, capsys):
    executor, shield = bundled_acting_settings(bundled_checkpoint("box-flip-push", "ours"))
    assert shield and executor  # the shipped flip policy acts under the shield, with its executor settings
    summary = _run(tmp_path, capsys, "--task", "box-flip-push")
    assert summary["tip_shield"] and summary["executor_overrides"] == dict(executor)


def test_critic_map_figure_greys_out_ruled_out_pairs(tmp_path, monkeypatch):
    """A shielded map has -inf where the shield rules a pair out; the figure still draws every point (matplotlib
    drops non-finite colours unless told otherwise)."""
    import matplotlib.pyplot as plt
    import numpy as np

    import pcpolicy

    figures = []
    monkeypatch.setattr(plt, "close", figures.append)

    rng = np.random.default_rng(0)
    points = rng.uniform(-0.05, 0.05, (40, 3)) + [0.3, 0.0, 0.03]
    observation = pcpolicy.Observation(object_points=points, background_points=rng.uniform(-1, 1, (40, 3)),
                                       goal_flow=np.tile([0.1, 0.0, 0.0], (40, 1)))
    q_map = rng.normal(size=(40, 2))
    q_map[20:] = -np.inf
    action = pcpolicy.Action(leg="FL", point_index=3, motion=np.array([1.0, 0.0, 0.0]))
    path = demo.critic_map_figure(observation, action, tmp_path / "map.png", q_map, 0.12, "shielded")
    assert path.stat().st_size > 1000
    object_scatters = [c for ax in figures[0].axes[:2] for c in ax.collections if c.get_label() == "observed object"]
    assert len(object_scatters) == 2
    for scatter in object_scatters:
        offsets = scatter.get_offsets()
        assert len(offsets) == 40 and np.ma.count_masked(offsets) == 0  # every point drawn
        assert int(np.isnan(np.ma.getdata(scatter.get_array())).sum()) == 20  # the ruled-out ones in grey


@pytest.mark.slow
def test_the_full_fidelity_demo_walks_where_the_chosen_contact_is_out_of_reach_and_films_the_walk(
        tmp_path, capsys, monkeypatch):
    refusals = iter([False])  # the first choice is refused once; then the controller's own answer
    real = demo.reachable_now

    def reachable(env, action):
        answer = next(refusals, None)
        return answer if answer is not None else real(env, action)

    monkeypatch.setattr(demo, "reachable_now", reachable)
    frames_per_walk = []
    real_walk = demo.LegManipEnv.walk_closer

    def walk(env):
        record = real_walk(env)
        frames_per_walk.append(len(env.frames))
        return record

    monkeypatch.setattr(demo.LegManipEnv, "walk_closer", walk)
    assert demo.main(["--task", "box-push-fixed", "--out", str(tmp_path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert summary["fidelity"] == "full" and summary["walk_closer"] and summary["walks"] == 1
    assert summary["executor_overrides"]["push_reach_m"] == 0.01  # the walking mode's reach test
    assert len(frames_per_walk) == 1 and frames_per_walk[0] >= 5  # the GIF holds the walk
    assert summary["steps"] >= 1 and (tmp_path / "demo.gif").stat().st_size > 1000
