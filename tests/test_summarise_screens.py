"""tools/summarise_screens.py: headlines, wins by object, and the episodes two screens split."""

import importlib.util
import json

import pytest

from tests._repo import ROOT

spec = importlib.util.spec_from_file_location("summarise_screens", ROOT / "tools" / "summarise_screens.py")
summarise_screens = importlib.util.module_from_spec(spec)
spec.loader.exec_module(summarise_screens)


def _write(path, wins, objects=None, seed=1):
    objects = objects or ["a"] * len(wins)
    rows = [{"index": i, "object": name, "success": won, "final_flow_m": 0.02 if won else 0.05, "steps": 3,
             "unreachable": 0, "falls": 0} for i, (name, won) in enumerate(zip(objects, wins, strict=True))]
    path.write_text(json.dumps({"seed": seed, "episodes": len(rows), "success_rate": sum(wins) / len(rows),
                                "mean_final_flow_m": 0.035, "unreachable": 2, "falls": 0, "per_episode": rows}))
    return path


def test_headline_by_object_and_paired_episodes(tmp_path):
    a = _write(tmp_path / "a.json", [True, True, False, False], ["x", "y", "x", "y"])
    b = _write(tmp_path / "b.json", [True, False, True, False])
    assert "2/4" in summarise_screens.headline(a) and "flow 3.5 cm" in summarise_screens.headline(a)
    assert [line.split() for line in summarise_screens.by_object(a)] == [["x", "1/2", "2.0", "5.0"],
                                                                          ["y", "1/2", "2.0", "5.0"]]
    assert summarise_screens.paired(a, b) == ([1], [2])


def test_files_of_other_episodes_or_without_rows_are_refused(tmp_path):
    a = _write(tmp_path / "a.json", [True, False])
    with pytest.raises(ValueError, match="do not hold the same episodes"):
        summarise_screens.paired(a, _write(tmp_path / "b.json", [True, False], seed=2))
    (tmp_path / "c.json").write_text(json.dumps({"success_rate": 0.5}))
    with pytest.raises(ValueError, match="no per_episode"):
        summarise_screens.headline(tmp_path / "c.json")


def test_mcnemar_p_is_the_exact_binomial_tail_of_the_split(capsys, tmp_path):
    assert summarise_screens.mcnemar_p(0, 0) == 1.0
    assert summarise_screens.mcnemar_p(3, 3) == 1.0
    assert summarise_screens.mcnemar_p(0, 6) == pytest.approx(2 / 64)  # all six one way: 2 * (1/2)^6
    assert summarise_screens.mcnemar_p(10, 8) == summarise_screens.mcnemar_p(8, 10) == pytest.approx(0.8145, abs=1e-4)
    a = _write(tmp_path / "a.json", [True, True, False, False])
    b = _write(tmp_path / "b.json", [True, False, True, False])
    assert summarise_screens.main(["--pair", str(a), str(b)]) == 0
    assert "exact McNemar p = 1.000" in capsys.readouterr().out


def test_pooled_pairs_add_up_the_wins_and_the_split(tmp_path):
    a1 = _write(tmp_path / "a1.json", [True, True, False, False])
    b1 = _write(tmp_path / "b1.json", [True, False, True, True])
    a2 = _write(tmp_path / "a2.json", [False, False], seed=2)
    b2 = _write(tmp_path / "b2.json", [True, True], seed=2)
    line = summarise_screens.pooled_pairs([("1", a1, b1), ("2", a2, b2)])
    assert line.startswith("1: 2 -> 3, 2: 0 -> 2; 2 -> 5 of 6;")
    assert "won by A alone 1, by B alone 4" in line
    assert f"McNemar p = {summarise_screens.mcnemar_p(1, 4):.3f}" in line
    with pytest.raises(ValueError, match="at least one pair"):
        summarise_screens.pooled_pairs([])
