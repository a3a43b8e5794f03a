"""The policies that ship as package data: each records how it was made, loads, and acts on a real observation."""

import hashlib
import json

import pytest

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import CHECKPOINT_DIR, bundled_checkpoint
from legmanip.methods import method_legs

BUNDLED = sorted(CHECKPOINT_DIR.glob("*.pt"))


def test_box_push_random_ships_a_learned_policy():
    # The demo's task: `legmanip demo` must find a learned policy, not fall back to the planning baseline.
    assert bundled_checkpoint("box-push-random", "ours") is not None


@pytest.mark.parametrize("path", BUNDLED, ids=[p.stem for p in BUNDLED])
def test_bundled_policy_records_its_making_and_acts(path):
    record = json.loads(path.with_suffix(".json").read_text())
    assert record["checkpoint"] == path.name
    assert record["command"].startswith("legmanip train ")
    assert isinstance(record["seed"], int) and record["env_steps"] > 0
    task, method, *variant = path.stem.split("__")
    assert method == record["method"] and len(variant) <= 1
    policy = pcpolicy.Policy.from_checkpoint(path)
    assert policy.legs == method_legs(method)

    env_task = record["task"] if task == "any" else task
    env = LegManipEnv(EnvConfig(task=env_task, sim="mujoco", fidelity="proxy", legs=policy.legs))
    obs, _ = env.reset(seed=0)
    action = policy.act(pcpolicy.Observation.from_dict(obs))
    env.close()
    assert action.leg in policy.legs and 0 <= action.point_index < env.config.perception.n_object


def test_the_history_of_each_bundled_name_ends_with_the_file_it_ships():
    # `legmanip report` reads it to tell a row measured with an earlier file of a name from one measured with this.
    history = json.loads((CHECKPOINT_DIR / "history.json").read_text())["files"]
    assert set(history) == {path.stem for path in BUNDLED}
    for path in BUNDLED:
        shas = [entry["sha256"] for entry in history[path.stem]]
        assert shas[-1] == hashlib.sha256(path.read_bytes()).hexdigest(), path.name
        assert len(set(shas)) == len(shas), path.name


def test_aliases_point_at_shipped_policies():
    aliases_path = CHECKPOINT_DIR / "aliases.json"
    aliases = json.loads(aliases_path.read_text()) if aliases_path.exists() else {}
    for name, target in aliases.items():
        task, method = name.split("__")
        assert (CHECKPOINT_DIR / f"{target}.pt").exists(), (name, target)
        assert bundled_checkpoint(task, method) == CHECKPOINT_DIR / f"{target}.pt"


def test_a_lateral_offset_picks_the_lateral_variant_where_one_ships():
    lateral = CHECKPOINT_DIR / "box-push-random__ours__lateral.pt"
    assert bundled_checkpoint("box-push-random", "ours", "lateral") == lateral
    assert json.loads(lateral.with_suffix(".json").read_text())["lateral_offset_m"] == [-0.2, 0.0]
    assert bundled_checkpoint("box-push-random", "ours") == CHECKPOINT_DIR / "box-push-random__ours.pt"
    # Without a variant of its own, a method falls back to its plain checkpoint.
    left = CHECKPOINT_DIR / "box-push-random__ours-left-leg.pt"
    assert bundled_checkpoint("box-push-random", "ours-left-leg", "lateral") == left


def test_a_bundled_policy_acts_with_the_settings_its_record_names(tmp_path):
    """`acts_with` in a bundled record: its executor settings and tip shield are what eval applies; a record
    without it adds nothing; a bad setting is named."""
    from legmanip.evaluate import bundled_acting_settings

    path = tmp_path / "box-flip-push__ours.pt"
    path.with_suffix(".json").write_text(json.dumps(
        {"acts_with": {"executor": {"reach_crouch_m": 0.05, "contact_standoff_m": 0.023}, "tip_shield": True}}))
    assert bundled_acting_settings(path) == ((("contact_standoff_m", 0.023), ("reach_crouch_m", 0.05)), True)
    path.with_suffix(".json").write_text(json.dumps({"command": "legmanip train ..."}))
    assert bundled_acting_settings(path) == ((), False)
    assert bundled_acting_settings(None) == ((), False)
    path.with_suffix(".json").write_text(json.dumps({"acts_with": {"executor": {"standoff": 0.02}}}))
    with pytest.raises(ValueError, match="acts_with"):
        bundled_acting_settings(path)


def test_a_bundled_policy_recentres_only_where_its_record_says_so(tmp_path):
    """`acts_with.recentre_m`: the flip policy's record re-centres at 10 cm where the run walks; no other bundled
    policy re-centres; a bad value is named."""
    from legmanip.evaluate import bundled_recentre_m, recentring

    for path in BUNDLED:
        expected = 0.1 if path.name == "box-flip-push__ours.pt" else None
        assert bundled_recentre_m(path) == expected, path.name
    assert recentring(True, None, bundled_recentre_m(CHECKPOINT_DIR / "box-flip-push__ours.pt")) == 0.1
    assert bundled_recentre_m(None) is None
    path = tmp_path / "box-flip-push__ours.pt"
    for bad in (0.0, -0.1, "far", float("inf")):
        path.with_suffix(".json").write_text(json.dumps({"acts_with": {"recentre_m": bad}}))
        with pytest.raises(ValueError, match="recentre_m"):
            bundled_recentre_m(path)


def test_eval_of_a_bundled_policy_applies_and_records_its_acting_settings(tmp_path):
    """Every bundled record with `acts_with` is applied by `legmanip eval` and shows in its JSON (one proxy
    episode); the command line's own settings win over the record's."""
    from legmanip import evaluate

    for path in BUNDLED:
        acts_with = json.loads(path.with_suffix(".json").read_text()).get("acts_with")
        if not acts_with:
            continue
        task, method = path.stem.split("__")[:2]
        out = tmp_path / f"{path.stem}.json"
        assert evaluate.main(["--task", task, "--method", method, "--fidelity", "proxy", "--episodes", "1",
                              "--executor", "settle_s=0.3", "--json", "--out", str(out)]) == 0
        result = json.loads(out.read_text())
        assert result["executor_overrides"] == acts_with["executor"] | {"settle_s": 0.3}
        for name, value in acts_with["executor"].items():
            assert result["executor"][name] == value
        assert (result["tip_shield"] is not None) == acts_with["tip_shield"]


RANKERS = sorted((CHECKPOINT_DIR / "rankers").glob("*.pt"))


def test_rankers_ship_for_the_multi_and_flip_policies_only():
    from legmanip.evaluate import bundled_ranker

    assert [p.name for p in RANKERS] == ["box-flip-push__ours.pt", "multi-push-random__ours.pt"]
    for task in ("multi-push-random", "multi-push-fixed", "box-flip-push"):
        assert bundled_ranker(bundled_checkpoint(task, "ours")) in RANKERS
    assert bundled_ranker(bundled_checkpoint("box-push-fixed", "ours")) is None and bundled_ranker(None) is None


@pytest.mark.parametrize("path", RANKERS, ids=[p.stem for p in RANKERS])
def test_each_bundled_ranker_records_its_making_serves_its_tasks_and_ranks_a_real_state(path):
    from legmanip.evaluate import (
        acting_stack,
        bundled_acting_settings,
        bundled_ranker,
        make_policy,
        ranker_acting_settings,
    )
    from legmanip.lookahead import lookahead_candidates
    from legmanip.rerank import RankedChoice, load_rankers

    record = json.loads(path.with_suffix(".json").read_text())
    for task in record["serves"]:
        assert bundled_ranker(bundled_checkpoint(task, "ours")) == path
    assert record["sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    proposer_file = CHECKPOINT_DIR / record["proposer"]
    assert record["proposer_sha256"] == hashlib.sha256(proposer_file.read_bytes()).hexdigest()
    members = load_rankers(path)
    assert len(members) == record["members"] and all(m.provenance["held_out_object_folds"] for m in members)
    # each member was fitted on one of the label sets the card lists (an ensemble may join several fits)
    fitted_on = {fit["states"] for fit in record["data"].get("fits", [record["data"]])}
    assert {m.provenance["states"] for m in members} == fitted_on
    task = record["serves"][0]
    executor, shield = bundled_acting_settings(proposer_file)
    env = LegManipEnv(EnvConfig(task=task, fidelity="proxy", legs=("FL", "FR"), executor_overrides=executor))
    env.reset(seed=0)
    proposer = acting_stack(make_policy("ours", task, proposer_file, 0, env.executor_config.motion_scale_m), "ours",
                            env, tip_shield=shield, reach_filter=False).policy
    settings = ranker_acting_settings(path)
    assert settings == {"gate_cm": record["acts_with"]["gate_cm"], "caution": record["acts_with"]["caution"],
                        "n_pairs": record["acts_with"]["pairs"]}
    action = RankedChoice(proposer, env, members, **settings).act(env.observation)
    assert any((a.leg, a.point_index) == (action.leg, action.point_index) for a in lookahead_candidates(env, proposer))
    env.close()


def test_eval_with_the_bundled_flip_ranker_acts_with_its_cards_settings_unless_told_otherwise(tmp_path):
    from legmanip import evaluate

    card = json.loads((CHECKPOINT_DIR / "rankers" / "box-flip-push__ours.json").read_text())
    acts_with = card["acts_with"]
    for flags, caution, pairs in (([], acts_with["caution"], acts_with["pairs"]),
                                  (["--rerank-caution", "2", "--rerank-pairs", "3"], 2.0, 3)):
        out = tmp_path / "eval.json"
        assert evaluate.main(["--task", "box-flip-push", "--method", "ours", "--fidelity", "proxy", "--episodes", "1",
                              "--seed", "0", "--rerank", "bundled", "--json", "--out", str(out), *flags]) == 0
        result = json.loads(out.read_text())
        assert result["rerank"]["caution"] == caution and result["rerank"]["pairs"] == pairs
        assert result["rerank"]["acts"] >= 1 and result["rerank"]["ranker_sha256"] == card["sha256"]
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-flip-push", "--method", "ours", "--episodes", "1", "--rerank", "bundled",
                       "--rerank-pairs", "0"])


def test_a_bundled_ranker_acts_by_default_only_where_its_card_says_and_none_turns_it_off(tmp_path):
    from legmanip import evaluate

    out = tmp_path / "eval.json"

    def rerank_of(*flags):
        assert evaluate.main(["--fidelity", "proxy", "--episodes", "1", "--seed", "0", "--json", "--out", str(out),
                              *flags]) == 0
        return json.loads(out.read_text())["rerank"]

    flip_card = json.loads((CHECKPOINT_DIR / "rankers" / "box-flip-push__ours.json").read_text())
    assert flip_card["default_for"] == ["box-flip-push"]
    default = rerank_of("--task", "box-flip-push", "--method", "ours")
    assert default["by_default"] and default["ranker_sha256"] == flip_card["sha256"]
    assert default["caution"] == flip_card["acts_with"]["caution"] and default["acts"] >= 1
    assert rerank_of("--task", "box-flip-push", "--method", "ours", "--rerank", "none") is None
    # the multi ranker serves multi-push-fixed on request only: its card names multi-push-random alone
    assert evaluate.default_ranker("multi-push-random", "ours", evaluate.bundled_checkpoint("multi-push-random",
                                                                                            "ours")) is not None
    assert evaluate.default_ranker("multi-push-fixed", "ours", evaluate.bundled_checkpoint("multi-push-fixed",
                                                                                           "ours")) is None
    assert evaluate.default_ranker("box-flip-push", "ours-left-leg", evaluate.bundled_checkpoint(
        "box-flip-push", "ours")) is None
    # a checkpoint of one's own, even a copy of the bundled file, acts alone: a ranker is fitted to one policy
    copy = tmp_path / "box-flip-push__ours.pt"
    copy.write_bytes((CHECKPOINT_DIR / "box-flip-push__ours.pt").read_bytes())
    assert rerank_of("--task", "box-flip-push", "--method", "ours", "--checkpoint", str(copy)) is None
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-flip-push", "--method", "ours", "--rerank", "none", "--rerank-caution", "1"])
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-push-random", "--method", "ours", "--rerank-pairs", "3"])
