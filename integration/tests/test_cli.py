"""Every `legmanip` subcommand resolves to a module with a main(argv)."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

from legmanip import cli


@pytest.mark.parametrize("command", sorted(cli.SUBCOMMANDS))
def test_subcommand_modules_have_main(command):
    module = importlib.import_module(cli.SUBCOMMANDS[command][0])
    assert callable(module.main)


def test_help_and_unknown_command(capsys):
    assert cli.main(["--help"]) == 0
    assert "demo" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        cli.main(["fly"])


def test_python_dash_m_legmanip_runs_the_same_command_line():
    done = subprocess.run([sys.executable, "-m", "legmanip", "bench", "--help"], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0 and "--updates" in done.stdout, done.stderr
    done = subprocess.run([sys.executable, "-m", "legmanip", "fly"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "invalid choice: 'fly'" in done.stderr


def test_eval_writes_the_issue_json_with_one_line_per_episode(tmp_path):
    """`legmanip eval --json --out`: the issue's keys, and per-episode lines that add up to the summary."""
    import json

    from legmanip import evaluate

    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--fidelity", "proxy", "--episodes",
                          "2", "--seed", "0", "--json", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    for key in ("task", "method", "sim", "fidelity", "episodes", "success_rate", "ci95", "mean_final_flow_m",
                "mean_steps", "falls", "unreachable"):
        assert key in result, key
    lines = result["per_episode"]
    assert [line["index"] for line in lines] == [0, 1]
    assert all(line["object"].startswith("box ") and line["object"].endswith(" cm") for line in lines)
    assert sum(line["success"] for line in lines) / 2 == result["success_rate"]
    assert sum(line["unreachable"] for line in lines) == result["unreachable"]
    assert abs(sum(line["final_flow_m"] for line in lines) / 2 - result["mean_final_flow_m"]) < 1e-4
    assert result["ci95"][0] <= result["success_rate"] <= result["ci95"][1]
    import legctl
    assert result["versions"]["legctl"] == legctl.__version__ and set(result["versions"]) == {
        "legmanip", "legsim", "legctl", "ptreg", "pcpolicy"}
    assert result["executor_overrides"] is None and result["executor"]["approach_clearance_m"] == 0.0
    assert result["objects_dir"] is None  # the standard object set
    assert result["task_overrides"] is None  # the task as defined
    assert result["tip_shield"] is None  # no shield unless asked for


def test_eval_executor_overrides_are_applied_recorded_and_checked(tmp_path, capsys):
    """`legmanip eval --executor NAME=VALUE` changes the executor after the task's settings, and the JSON says so;
    a bad item stops the command before any episode runs, naming it."""
    import json

    from legmanip import evaluate

    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-flip-push", "--method", "planning", "--fidelity", "proxy", "--episodes",
                          "1", "--executor", "approach_clearance_m=0", "--json", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["executor_overrides"] == {"approach_clearance_m": 0.0}
    assert result["executor"]["approach_clearance_m"] == 0.0
    assert result["executor"]["primitive_timeout_s"] == 8.0  # the task's own setting
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--executor", "clearance=0"])
    assert "executor override 'clearance=0'" in capsys.readouterr().err


def test_eval_task_settings_change_the_episodes_and_are_recorded(tmp_path, capsys):
    """`legmanip eval --task-set NAME=VALUE` changes what the task draws (here the box's size range, which the
    per-episode object names show), the JSON records it, and a bad item stops the command naming it."""
    import json

    from legmanip import evaluate

    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--fidelity", "proxy", "--episodes",
                          "1", "--task-set", "box_height=0.09,0.09", "--task-set", "object_friction=0.7", "--json",
                          "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["task_overrides"] == {"box_height": [0.09, 0.09], "object_friction": 0.7}
    assert result["per_episode"][0]["object"].endswith("x 9.0 cm")
    for bad, message in (("box_height=0.09", "two comma-separated numbers"), ("goal=fixed", "NAME one of"),
                         ("lateral_offset_m=0,0.1", "its own flag, --lateral-offset")):
        with pytest.raises(SystemExit):
            evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--task-set", bad])
        assert message in capsys.readouterr().err


def test_eval_start_phase_counts_the_planners_flip_and_the_report_keeps_it_apart(tmp_path):
    """`legmanip eval --start-phase planning-flip`: the planner flips first (episode 0 comes up goal face up in
    one step), that step counts in the episode's steps, the JSON records the phase, and the report labels the
    row and leaves it out of the paper's comparison."""
    import json

    from legmanip import evaluate, report

    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-flip-push", "--method", "planning", "--fidelity", "proxy", "--episodes",
                          "1", "--start-phase", "planning-flip", "--executor", "approach_clearance_m=0",
                          "--json", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["start_phase"] == "planning-flip"
    assert result["per_episode"][0]["steps"] >= 2  # the flip, then at least one push
    assert result["per_episode"][0]["start_phase_ok"] is True and result["start_phase_ok"] == 1
    assert report.task_label(result) == "box-flip-push (planning flips first)"
    full = result | {"fidelity": "full"}
    assert report.coverage([full], walking=False)[("box-flip-push", "mujoco", "planning")] == []
    assert report.coverage([full | {"start_phase": None}], walking=False)[("box-flip-push", "mujoco", "planning")] == [
        full | {"start_phase": None}]


def test_eval_tip_shield_acts_low_and_level_and_is_recorded(tmp_path, capsys):
    """`legmanip eval --tip-shield`: the bundled policy acts under the shield (every box-push step has its goal
    face up), the JSON records its settings and counters, the report labels the row; other methods are refused."""
    import json

    from legmanip import evaluate, report

    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-push-fixed", "--method", "ours", "--fidelity", "proxy", "--episodes", "1",
                          "--tip-shield", "--json", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    shield = result["tip_shield"]
    assert shield["tilt_deg"] == 30.0 and shield["max_contact_height_m"] == 0.035
    assert shield["acts"] == result["mean_steps"] and shield["shielded"] == shield["acts"]
    assert report.method_label(result) == "ours (tip shield)"
    import hashlib

    from legmanip.evaluate import bundled_checkpoint
    assert result["checkpoint_sha256"] == hashlib.sha256(
        bundled_checkpoint("box-push-fixed", "ours").read_bytes()).hexdigest()
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--tip-shield"])
    assert "--tip-shield constrains a learned critic map" in capsys.readouterr().err
