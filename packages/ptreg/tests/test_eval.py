"""The benchmark command's plumbing: output format, --objects meshes, bad paths."""

import json

import numpy as np
import open3d as o3d
import pytest

from ptreg.__main__ import main
from ptreg.evaluate import SUCCESS_ROT_DEG, benchmark_cases, evaluate, evaluate_cases
from ptreg.shapes import random_urdf_shape


def test_eval_output_format_on_obj_directory(tmp_path):
    box = o3d.geometry.TriangleMesh.create_box(0.08, 0.05, 0.04)
    cone = o3d.geometry.TriangleMesh.create_cone(radius=0.03, height=0.07)
    o3d.io.write_triangle_mesh(str(tmp_path / "box.obj"), box)
    o3d.io.write_triangle_mesh(str(tmp_path / "cone.obj"), cone)
    table = evaluate(["icp", "multi-icp"], n=2, seed=0, objects_dir=str(tmp_path))
    assert set(table) == {"methods"} and set(table["methods"]) == {"icp", "multi-icp"}
    for row in table["methods"].values():
        assert set(row) == {"success_rate", "rot_err_deg", "trans_err_m", "ms_per_call"}
        assert set(row["rot_err_deg"]) == {"median", "mean"} and set(row["trans_err_m"]) == {"median", "mean"}
        assert 0.0 <= row["success_rate"] <= 1.0 and row["ms_per_call"] > 0


def test_per_case_results_agree_with_the_table():
    cases = benchmark_cases(4, seed=2)
    results = evaluate_cases("icp", cases, seed=2)
    assert results.rot_err_deg.shape == results.trans_err_m.shape == results.success.shape == (4,)
    assert np.all(results.seconds > 0) and np.all(np.isfinite(results.rot_err_deg))
    assert np.all(results.success <= (results.rot_err_deg < SUCCESS_ROT_DEG))
    row = evaluate(["icp"], n=4, seed=2)["methods"]["icp"]
    assert row["success_rate"] == results.success.mean()
    assert row["rot_err_deg"]["median"] == pytest.approx(np.median(results.rot_err_deg))


def test_cli_json(capsys):
    assert main(["eval", "--methods", "icp", "--n", "2", "--seed", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert "icp" in out["methods"]


def test_benchmark_cases_follow_the_task_distribution():
    cases = benchmark_cases(12, seed=4)
    for case in cases:
        distance = np.linalg.norm(case.camera_position - case.source.mean(axis=0))
        assert 0.2 < distance < 0.7
        assert 10 <= len(case.source) <= 400 and len(case.target) == 1000
        T = case.T_target_source
        assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-9)
        moved = case.source.mean(axis=0) @ T[:3, :3].T + T[:3, 3] - case.source.mean(axis=0)
        assert np.linalg.norm(moved) < 0.25  # 20 cm of translation + rotation about the shape centre
    assert all(c.name.startswith("random_urdfs/9") for c in cases)  # held-out shapes only


def test_missing_objects_dir_and_reserved_indices_raise(tmp_path):
    with pytest.raises(FileNotFoundError):
        evaluate(["icp"], n=1, seed=0, objects_dir=str(tmp_path))
    with pytest.raises(ValueError, match="reserved for legsim"):
        random_urdf_shape(42)


def test_bench_times_every_method_in_both_forms(capsys):
    assert main(["bench", "--methods", "icp", "--n", "2", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result["methods"]) == {"icp"} and set(result["register_near"]) == {"icp"}
    assert result["methods"]["icp"]["ms_per_call"] > 0 and result["register_near"]["icp"]["ms_per_call"] > 0
    assert all(ms > 0 for ms in result["processing"].values())
