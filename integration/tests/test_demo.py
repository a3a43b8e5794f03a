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
    assert 1 <= summary["steps"] <= 7 and summary["final_flow_m"] == summary["flow_per_step_m"][-1]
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
