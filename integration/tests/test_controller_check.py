"""Closed-loop controller checks (short versions) in both simulators; the full matrix is marked slow."""

import json

import numpy as np
import pytest

from legmanip import controller_check as cc

REQUIRED = {"scenario", "sim", "fell", "metrics", "mpc_solve_ms_median", "realtime_factor", "pass"}

# Default suite: a spread over scenarios and both simulators that fits ~1-2 minutes on two busy cores.
FAST_CASES = [("track_FL", "mujoco"), ("walk", "mujoco"), ("push_recovery", "pybullet"), ("lift_FR", "pybullet"),
              ("proxy_track_FR", "mujoco")]
SLOW_CASES = [(s, b) for b in ("mujoco", "pybullet") for s in cc.SCENARIOS
              if (s, b) not in FAST_CASES and (s, b) != ("stand", "mujoco")]


def _check(result: dict) -> None:
    assert REQUIRED <= set(result), set(result)
    assert result["fell"] is False, result
    assert np.isfinite(result["mpc_solve_ms_median"]) and result["realtime_factor"] > 0
    name = result["scenario"].removeprefix("proxy_")
    family = name.split("_")[0] if name != "push_recovery" else "push_recovery"
    for metric, bound in cc.TARGETS[family].items():
        assert result[metric] < bound, (metric, result[metric], bound, result)
    assert result["pass"] is True, result


def test_cli_stand_mujoco_json(capsys):
    code = cc.main(["--sim", "mujoco", "--short", "--json", "--scenario", "stand"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["pass"] is True and report["short"] is True
    assert [r["scenario"] for r in report["results"]] == ["stand"]
    _check(report["results"][0])


@pytest.mark.parametrize(("scenario", "sim"), FAST_CASES)
def test_short_scenario(scenario, sim):
    _check(cc.run_scenario(scenario, sim, short=True).to_dict())


@pytest.mark.slow
@pytest.mark.parametrize(("scenario", "sim"), SLOW_CASES)
def test_short_scenario_rest(scenario, sim):
    _check(cc.run_scenario(scenario, sim, short=True).to_dict())


@pytest.mark.slow
@pytest.mark.parametrize("sim", ["mujoco", "pybullet"])
def test_full_controller_check(sim):
    report = cc.run_checks([sim], short=False)
    for result in report["results"]:
        _check(result)
    assert report["pass"]


@pytest.mark.parametrize("sim", ["mujoco", pytest.param("pybullet", marks=pytest.mark.slow)])
def test_push_box_moves_it(sim):
    result = cc.run_scenario("push_box_FL", sim).to_dict()
    assert result["fell"] is False and result["completed"] == 1.0
    assert 0.05 < result["box_dx_m"] < 0.2 and abs(result["box_dy_m"]) < 0.03
    assert result["pass"] is True


def test_kalman_estimator_closes_the_loop():
    """The controller on legctl's IMU + leg-kinematics Kalman filter instead of simulator ground truth."""
    result = cc.run_scenario("walk", "mujoco", short=True, estimator="kalman").to_dict()
    _check(result)


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown scenario"):
        cc.run_scenario("dance", "mujoco")
    with pytest.raises(SystemExit):
        cc.main(["--sim", "gazebo"])


def test_a_crashing_scenario_is_reported_not_raised(monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("simulated crash")

    monkeypatch.setattr(cc, "run_scenario", boom)
    report = cc.run_checks(["mujoco"], ["stand", "walk"])
    assert report["pass"] is False
    assert [r["scenario"] for r in report["results"]] == ["stand", "walk"]
    assert all("simulated crash" in r["error"] for r in report["results"])


@pytest.mark.slow
@pytest.mark.parametrize("sim", ["mujoco", "pybullet"])
def test_press_force_grows_with_motion_and_is_capped(sim):
    result = cc.run_scenario("press_FL", sim).to_dict()
    assert result["fell"] is False and result["box_moved_m"] < 0.01
    assert result["push_force_5cm_N"] + 3.0 < result["push_force_10cm_N"] <= 40.0 + 1e-6
    assert result["pass"] is True
