"""The two backends agree (fast parts here; the full `crosscheck` command is a slow test)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from legsim import crosscheck as cc


def test_camera_clouds_agree_and_lie_on_the_true_surfaces():
    clouds = {b: cc.camera_clouds(b) for b in ("mujoco", "pybullet")}
    for backend, (_, accuracy) in clouds.items():
        assert max(accuracy.values()) < 5e-4, backend
    for name in clouds["mujoco"][0]:
        a, b = clouds["mujoco"][0][name], clouds["pybullet"][0][name]
        assert len(a) > 100
        assert abs(len(a) - len(b)) <= 0.02 * len(a)
        assert cc._chamfer(a, b) < 0.005


def test_box_rests_at_half_height_in_both():
    heights = [cc.box_rest_height(b) for b in ("mujoco", "pybullet")]
    np.testing.assert_allclose(heights, 0.03, atol=5e-4)


def test_push_path_is_continuous_and_returns():
    ts = np.linspace(0, 2.5, 2501)
    path = np.array([cc.push_foot_path(t) for t in ts])
    assert np.max(np.linalg.norm(np.diff(path, axis=0), axis=1)) < 1e-3  # < 1 mm per 1 ms step
    assert path[:, 0].max() - path[0, 0] > 0.15


@pytest.mark.slow
def test_crosscheck_command_passes():
    out = subprocess.run([sys.executable, "-m", "legsim", "crosscheck", "--json"], capture_output=True, text=True,
                         check=False, timeout=600)
    result = json.loads(out.stdout)
    names = {c["name"] for c in result["checks"]}
    assert {"stand_height_m", "box_rest_z_m", "camera_chamfer_m", "proxy_push_dx_m"} <= names
    for check in result["checks"]:
        assert set(check) >= {"name", "mujoco", "pybullet", "diff", "tolerance", "pass"}
    assert result["pass"], result
    assert out.returncode == 0


def test_info_command_reports_the_contract():
    out = subprocess.run([sys.executable, "-m", "legsim", "info", "--json"], capture_output=True, text=True,
                         check=True, timeout=120)
    info = json.loads(out.stdout)
    assert info["backends"] == ["mujoco", "pybullet"]
    assert info["robot"]["legs"] == ["FL", "FR", "RL", "RR"]
    assert len(info["robot"]["joints"]) == 12
    assert info["object_sets"] == {"multi": {"train": 27, "test": 10}}
    assert info["robot"]["mass_kg"] == pytest.approx(12.75, abs=0.02)
