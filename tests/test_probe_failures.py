"""tools/probe_failures.py: a step probe's log split into episodes, and the lost ones printed step by step."""

import importlib.util
import json

import pytest

from tests._repo import ROOT

spec = importlib.util.spec_from_file_location("probe_failures", ROOT / "tools" / "probe_failures.py")
probe_failures = importlib.util.module_from_spec(spec)
spec.loader.exec_module(probe_failures)


def _step(step, flow_before, flow_after, x=0.3):
    state = {"goal_error_deg": 0.0, "tilt_deg": 0.0, "object_base": [x, 0.1, -0.26]}
    return "STEP " + json.dumps({"step": step, "leg": "FL", "before": state | {"flow_cm": flow_before},
                                 "after": state | {"flow_cm": flow_after}, "push": [0.1, 0.0, 0.0]})


def test_the_lost_episode_is_printed_with_its_walk_and_the_won_one_is_not():
    walk = "WALK " + json.dumps({"steps_so_far": 1, "before": {"object_base": [0.5, 0.1, -0.26]},
                                 "after": {"object_base": [0.3, 0.1, -0.26]}})
    log = [_step(1, 10.0, 2.0), "episode 0: success=True", _step(1, 12.0, 8.0), walk, _step(2, 8.0, 9.0), "noise"]
    episodes = probe_failures.probe_episodes(log)
    assert [[kind for kind, _ in e] for e in episodes] == [["STEP"], ["STEP", "WALK", "STEP"]]
    outcomes = [{"success": True, "object": "a", "final_flow_m": 0.02, "walks": 0},
                {"success": False, "object": "b", "final_flow_m": 0.09, "walks": 1}]
    lines = probe_failures.failure_lines(episodes, outcomes)
    assert lines[0] == "episode 1: b, final flow 9.0 cm, walks 1"
    assert lines[2].startswith("  walk after step 1: object [0.5, 0.1] -> [0.3, 0.1]")
    assert not any(line.startswith("episode 0") for line in lines)
    assert "3 steps" in lines[-1] and "1 worse" in lines[-1]  # all three steps at 31 cm from the base
    with pytest.raises(ValueError, match="holds 2 episodes"):
        probe_failures.failure_lines(episodes, outcomes[:1])
