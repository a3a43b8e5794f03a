"""tools/bundle_policy.py: a bundle record keeps each evaluation's headline and by-object successes, not its rows,
and cuts the records it chains to the same way."""

import importlib.util
import json

from tests._repo import ROOT

spec = importlib.util.spec_from_file_location("bundle_policy", ROOT / "tools" / "bundle_policy.py")
bundle_policy = importlib.util.module_from_spec(spec)
spec.loader.exec_module(bundle_policy)


def _result(successes):
    rows = [{"index": i, "object": name, "success": won, "final_flow_m": 0.01, "steps": 3, "unreachable": 0,
             "falls": 0} for i, (name, won) in enumerate(successes)]
    return {"task": "multi-push-fixed", "method": "ours", "sim": "mujoco", "fidelity": "full", "seed": 0,
            "episodes": len(rows), "success_rate": sum(w for _, w in successes) / len(rows), "ci95": [0.1, 0.9],
            "falls": 0, "unreachable": 0, "executor": {"motion_scale_m": 0.12}, "per_episode": rows}


def test_an_evaluation_is_recorded_by_its_headline_and_successes_by_object():
    headline = bundle_policy.eval_headline(_result([("a", True), ("b", False), ("a", False)]), "out/x.json")
    assert "per_episode" not in headline and "executor" not in headline
    assert headline["by_object"] == {"a": "1/2", "b": "0/1"}
    assert headline["success_rate"] == 1 / 3 and headline["source"] == "out/x.json"
    # a headline cut again keeps what it had
    assert bundle_policy.eval_headline(headline) == headline


def test_the_records_a_fine_tune_chains_to_are_cut_too():
    inner = {"checkpoint": "x.pt", "evaluations": [_result([("a", True)])]}
    outer = {"checkpoint": "y.pt", "evaluations": [_result([("b", True)])],
             "init_from": {"path": "x.pt", "record": inner}}
    shrunk = bundle_policy._shrunk(outer)
    assert shrunk["evaluations"][0]["by_object"] == {"b": "1/1"}
    assert "per_episode" not in shrunk["init_from"]["record"]["evaluations"][0]
    assert outer["evaluations"][0]["per_episode"]  # the input is not changed


def _run_dir(tmp_path):
    (tmp_path / "tb").mkdir()
    (tmp_path / "tb" / "progress.csv").write_text(
        "time/total_timesteps,rollout/success_rate\n1000,0.2\n2000,0.4\n3000,0.6\n")
    (tmp_path / "resumes.jsonl").write_text('{"at_steps": 1500}\n{"at_steps": 2500}\n')
    (tmp_path / "evals.jsonl").write_text(
        '{"steps": 2000, "success_rate": 0.5}\n{"steps": 3000, "success_rate": 0.7}\n')
    return tmp_path


def test_a_policy_picked_before_the_run_ends_is_recorded_with_what_the_run_did_up_to_it(tmp_path):
    run = _run_dir(tmp_path)
    assert bundle_policy._last_progress_row(run)["time/total_timesteps"] == "3000"
    assert bundle_policy._last_progress_row(run, 2200)["time/total_timesteps"] == "2000"
    assert bundle_policy._last_progress_row(run, 500) == {}
    assert [r["at_steps"] for r in bundle_policy._continuations(run)] == [1500, 2500]
    assert [r["at_steps"] for r in bundle_policy._continuations(run, 2200)] == [1500]
    assert [e["steps"] for e in bundle_policy._training_evals(run)] == [2000, 3000]
    assert [e["steps"] for e in bundle_policy._training_evals(run, 2200)] == [2000]


def test_the_record_of_a_replaced_starting_policy_is_not_taken_for_its_own(tmp_path):
    start = tmp_path / "start.pt"
    (tmp_path / "start.json").write_text('{"checkpoint": "start.pt", "sha256": "aaaa", "evaluations": []}')
    chained = bundle_policy._init_from({"init_from": {"path": str(start), "sha256": "aaaa"}})
    assert chained["record"]["sha256"] == "aaaa"
    # the file was bundled over since the run started from it
    (tmp_path / "start.json").write_text('{"checkpoint": "start.pt", "sha256": "bbbb", "evaluations": []}')
    chained = bundle_policy._init_from({"init_from": {"path": str(start), "sha256": "aaaa"}})
    assert chained["record"] is None and "another policy" in chained["record_note"]


def test_a_bundled_file_is_added_to_its_name_history_once(tmp_path):
    path = tmp_path / "history.json"
    path.write_text('{"about": "x", "files": {"a__ours": [{"sha256": "1", "legmanip": "0.1.0"}]}}')
    bundle_policy.append_history(path, "a__ours", "2", "0.1.5")
    bundle_policy.append_history(path, "a__ours", "2", "0.1.6")  # bundled again: the same file
    bundle_policy.append_history(path, "b__ours", "3", "0.1.6")
    files = json.loads(path.read_text())["files"]
    assert files["a__ours"] == [{"sha256": "1", "legmanip": "0.1.0"}, {"sha256": "2", "legmanip": "0.1.5"}]
    assert files["b__ours"] == [{"sha256": "3", "legmanip": "0.1.6"}]
