"""The candidate ranker: its features, that fitting it lowers the regret on held-out states, that it acts among the
policy's own candidates, and its collect / fit / eval commands."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

import pcpolicy
from legmanip import evaluate, rerank
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import acting_stack, bundled_checkpoint, make_policy, reset_to_episode
from legmanip.lookahead import lookahead_candidates
from legmanip.reach_filter import ReachabilityFilter
from legmanip.report import method_label


def test_planar_motion_recovers_a_known_turn_and_shift():
    rng = np.random.default_rng(0)
    points = rng.uniform(-0.05, 0.05, size=(1, 200, 3))
    yaw, shift = 0.3, np.array([0.05, -0.02])
    turn = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    centred = points[0, :, :2] - points[0, :, :2].mean(0)
    moved = centred @ turn.T + points[0, :, :2].mean(0) + shift
    flow = np.zeros_like(points)
    flow[0, :, :2] = moved - points[0, :, :2]
    got_yaw, got_shift = rerank.planar_motion(points, flow)
    assert got_yaw[0] == pytest.approx(yaw, abs=1e-9)
    np.testing.assert_allclose(got_shift[0], shift, atol=1e-9)


def test_features_have_their_shape_the_lever_arms_sign_and_refuse_bad_input():
    points = np.array([[[0.0, 0.0, 0.0], [0.0, -0.04, 0.02], [0.0, 0.04, 0.02], [0.02, 0.0, 0.04]]])
    flow = np.tile([0.05, 0.0, 0.0], (1, 4, 1))
    push_x = np.array([[[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]])
    features = rerank.candidate_features(points, flow, np.array([[1, 2]]), push_x, np.array([[0, 1]]),
                                         motion_scale_m=0.12)
    assert features.shape == (1, 2, rerank.N_FEATURES) and np.isfinite(features).all()
    lever = features[0, :, 20]  # a push along +x below the centroid (in y) turns the object anticlockwise
    assert lever[0] > 0 > lever[1]
    with pytest.raises(ValueError, match="expected"):
        rerank.candidate_features(points, flow[:, :3], np.array([[1, 2]]), push_x, np.array([[0, 1]]),
                                  motion_scale_m=0.12)
    with pytest.raises(ValueError, match="non-finite"):
        rerank.candidate_features(points * np.nan, flow, np.array([[1, 2]]), push_x, np.array([[0, 1]]),
                                  motion_scale_m=0.12)


def synthetic_labels(n_states: int, seed: int) -> dict:
    """States where a candidate's one-step progress is how well its push lines up with the goal's direction, the
    policy's own pick (slot 0) being a random one of them."""
    rng = np.random.default_rng(seed)
    k, n = 5, 64
    points = rng.normal(scale=0.03, size=(n_states, n, 3))
    heading = rng.uniform(-np.pi, np.pi, size=n_states)
    flow = np.zeros_like(points)
    flow[..., 0], flow[..., 1] = 0.1 * np.cos(heading)[:, None], 0.1 * np.sin(heading)[:, None]
    angle = rng.uniform(-np.pi, np.pi, size=(n_states, k))
    motion = np.stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)], axis=-1)
    progress = 0.05 * np.cos(angle - heading[:, None])
    return {"object_points": points.astype(np.float32), "goal_flow": flow.astype(np.float32),
            "flow_before": np.full(n_states, 0.1), "cand_leg": rng.integers(0, 2, size=(n_states, k)),
            "cand_point": rng.integers(0, n, size=(n_states, k)), "cand_motion": motion.astype(np.float32),
            "cand_flow": 0.1 - progress, "cand_valid": np.ones((n_states, k), dtype=bool),
            "cand_next_options": np.full((n_states, k), -1), "episode": np.arange(n_states),
            "object": np.array([f"blob{i % 6:03d}" for i in range(n_states)]), "motion_scale_m": 0.12}


def test_fitting_the_ranker_lowers_its_regret_on_held_out_objects_below_the_policys_pick():
    labels = synthetic_labels(600, seed=1)
    fit_rows, held_rows, held = next(rerank.held_out_object_folds(labels["object"], folds=1))
    assert held and not set(labels["object"][fit_rows]) & set(held)
    untrained = rerank.ranking_report(rerank.CandidateRanker(), labels, held_rows)
    ranker = rerank.fit_ranker(labels, epochs=15, win_bonus_m=0.0, rows=fit_rows)
    report = rerank.ranking_report(ranker, labels, held_rows)
    assert report["regret_ranker_cm"] < 0.3 * report["regret_own_cm"]
    assert report["regret_ranker_cm"] < 0.5 * untrained["regret_ranker_cm"]


def test_a_flip_penalty_teaches_the_ranker_to_pick_the_candidates_that_flip():
    # Candidates with a contact high on the object flip it (the goal face comes up) but leave 1 cm more flow.
    labels = synthetic_labels(600, seed=5)
    rows = np.arange(600)[:, None]
    high = labels["object_points"][rows, labels["cand_point"], 2] > 0.02
    labels["cand_flow"] = labels["cand_flow"] + 0.01 * high
    labels["tilt_before"], labels["cand_tilt"] = np.full(600, 90.0), np.where(high, 4.0, 90.0)
    plain, _ = rerank._targets(labels, 0.0, 0.03, 0.0)
    flip, _ = rerank._targets(labels, 0.0, 0.03, 0.0, flip_penalty_m=0.10)
    np.testing.assert_allclose(flip - plain, high * 0.10 / rerank.PROGRESS_SCALE_M)
    fit_rows, held_rows, _ = next(rerank.held_out_object_folds(labels["object"], folds=1))
    some = held_rows[high[held_rows].any(axis=1)]  # held-out states where some candidate flips

    def flips_picked(penalty):
        ranker = rerank.fit_ranker(labels, epochs=15, win_bonus_m=0.0, flip_penalty_m=penalty, rows=fit_rows)
        features = torch.as_tensor(rerank.candidate_features(*[labels[key][some] for key in (
            "object_points", "goal_flow", "cand_point", "cand_motion", "cand_leg")], motion_scale_m=0.12))
        with torch.no_grad():
            pick = ranker(features).numpy().argmax(axis=1)
        return float(np.mean(high[some, pick]))

    with_penalty, without = flips_picked(0.10), flips_picked(0.0)
    assert with_penalty > 0.8 and without < 0.5
    report = rerank.ranking_report(rerank.fit_ranker(labels, epochs=1, rows=fit_rows), labels, held_rows,
                                   flip_penalty_m=0.10)
    assert report["regret_own_cm"] > 0


def test_labels_without_goal_tilts_load_but_refuse_a_flip_penalty(tmp_path):
    labels = synthetic_labels(20, seed=4)
    np.savez(tmp_path / "old.npz", **{key: labels[key] for key in rerank.DATA_KEYS}, motion_scale_m=0.12)
    loaded = rerank.load_labels([tmp_path / "old.npz"])
    assert np.isnan(loaded["tilt_before"]).all() and loaded["cand_tilt"].shape == loaded["cand_flow"].shape
    rerank.fit_ranker(loaded, epochs=1)
    with pytest.raises(ValueError, match="goal tilts"):
        rerank.fit_ranker(loaded, epochs=1, flip_penalty_m=0.10)
    with pytest.raises(ValueError, match="goal tilts"):
        rerank.ranking_report(rerank.fit_ranker(loaded, epochs=1), loaded, np.arange(20), flip_penalty_m=0.10)
    with pytest.raises(ValueError, match="flip_penalty_m"):
        rerank.fit_ranker(loaded, epochs=1, flip_penalty_m=-1.0)


def test_a_robust_fit_targets_each_candidates_mean_over_its_jittered_runs(tmp_path):
    labels = synthetic_labels(30, seed=4)
    rng = np.random.default_rng(0)
    labels["tilt_before"] = np.full(30, 90.0)
    labels["cand_tilt"] = np.where(rng.random((30, 5)) < 0.5, 90.0, 2.0)
    labels["cand_jitter_flow"] = labels["cand_flow"][..., None] + rng.normal(0, 0.01, size=(30, 5, 3))
    labels["cand_jitter_tilt"] = np.where(rng.random((30, 5, 3)) < 0.5, 90.0, 2.0)
    robust, valid = rerank._targets(labels, 0.10, 0.03, 0.0, 0.10, robust=True)
    each = [rerank._targets(dict(labels, cand_flow=labels["cand_jitter_flow"][..., r],
                                 cand_tilt=labels["cand_jitter_tilt"][..., r]), 0.10, 0.03, 0.0, 0.10)[0]
            for r in range(3)]
    np.testing.assert_allclose(robust, np.mean([rerank._targets(labels, 0.10, 0.03, 0.0, 0.10)[0]] + each, axis=0))
    assert valid.all()
    ranker = rerank.fit_ranker(labels, epochs=1, flip_penalty_m=0.10, robust=True)
    assert ranker.provenance["robust"] is True
    bare = {key: value for key, value in labels.items() if key not in rerank.JITTER_KEYS}
    with pytest.raises(ValueError, match="jittered runs"):
        rerank.fit_ranker(bare, epochs=1, robust=True)
    # load_labels keeps the jittered runs only where every file has as many
    arrays = {key: value for key, value in labels.items() if key != "motion_scale_m"}
    np.savez(tmp_path / "jittered.npz", **arrays, motion_scale_m=0.12)
    np.savez(tmp_path / "plain.npz", **{k: v for k, v in arrays.items() if k not in rerank.JITTER_KEYS},
             motion_scale_m=0.12)
    assert rerank.load_labels([tmp_path / "jittered.npz"])["cand_jitter_flow"].shape == (30, 5, 3)
    assert "cand_jitter_flow" not in rerank.load_labels([tmp_path / "jittered.npz", tmp_path / "plain.npz"])


def test_a_cautious_pick_overrides_the_policys_pick_only_where_the_members_agree():
    agree = np.array([[0.0, 2.0, 1.0], [0.2, 2.2, 0.9], [-0.1, 1.9, 1.1]])  # (members, candidates), cm
    assert rerank.cautious_pick(agree) == 1
    split = np.array([[0.0, 4.0, 0.0], [0.0, -3.0, 0.0], [0.0, 0.5, 0.0]])  # one member likes candidate 1
    assert rerank.cautious_pick(split) == 0 and rerank.cautious_pick(split, caution=0.0) == 1
    assert rerank.cautious_pick(agree, gate_cm=3.0) == 0
    np.testing.assert_array_equal(rerank.cautious_pick(np.stack([agree, split], axis=1)), [1, 0])


def test_the_ranker_saves_and_loads_and_refuses_other_files(tmp_path):
    ranker = rerank.fit_ranker(synthetic_labels(40, seed=2), epochs=1)
    ranker.save(tmp_path / "r.pt")
    loaded = rerank.CandidateRanker.load(tmp_path / "r.pt")
    features = rerank.candidate_features(*[synthetic_labels(3, 3)[key] for key in (
        "object_points", "goal_flow", "cand_point", "cand_motion", "cand_leg")], motion_scale_m=0.12)
    import torch

    with torch.no_grad():
        np.testing.assert_array_equal(ranker(torch.as_tensor(features)), loaded(torch.as_tensor(features)))
    assert loaded.provenance["epochs"] == 1
    members = [ranker, rerank.fit_ranker(synthetic_labels(40, seed=2), epochs=1, seed=1)]
    rerank.save_rankers(tmp_path / "ensemble.pt", members)
    back = rerank.load_rankers(tmp_path / "ensemble.pt")
    assert len(back) == 2 and len(rerank.load_rankers(tmp_path / "r.pt")) == 1
    with torch.no_grad():
        np.testing.assert_array_equal(members[1](torch.as_tensor(features)), back[1](torch.as_tensor(features)))
    with pytest.raises(ValueError, match="CandidateRankers"):
        rerank.RankedChoice(None, None, [])
    with pytest.raises(ValueError, match="ensemble of 2"):
        rerank.CandidateRanker.load(tmp_path / "ensemble.pt")
    # the one-ranker kind written until legmanip 0.1.36 still loads
    torch.save({"kind": "legmanip.CandidateRanker", "width": ranker.width, "state": ranker.state_dict(),
                "provenance": ranker.provenance}, tmp_path / "old.pt")
    with torch.no_grad():
        np.testing.assert_array_equal(ranker(torch.as_tensor(features)),
                                      rerank.CandidateRanker.load(tmp_path / "old.pt")(torch.as_tensor(features)))
    torch.save({"critic": {}}, tmp_path / "other.pt")
    with pytest.raises(ValueError, match="not a legmanip CandidateRanker"):
        rerank.CandidateRanker.load(tmp_path / "other.pt")
    np.savez(tmp_path / "bad.npz", episode=np.arange(3))
    with pytest.raises(ValueError, match="lacks"):
        rerank.load_labels([tmp_path / "bad.npz"])


def test_ranked_choice_acts_with_one_of_the_policys_candidates_and_a_high_gate_keeps_its_pick():
    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy", legs=("FL", "FR")))
    policy = acting_stack(make_policy("ours", "box-push-random", bundled_checkpoint("box-push-random", "ours"), 0,
                                      env.executor_config.motion_scale_m), "ours", env, tip_shield=False,
                          reach_filter=False).policy
    reset_to_episode(env, 0, 0)
    ranker = rerank.fit_ranker(synthetic_labels(40, seed=4), epochs=1)
    candidates = lookahead_candidates(env, policy)
    chooser = rerank.RankedChoice(policy, env, ranker)
    action = chooser.act(env.observation)
    assert any(a.point_index == action.point_index and a.leg == action.leg and np.array_equal(a.motion, action.motion)
               for a in candidates)
    pick = ReachabilityFilter(policy, env).act(env.observation)
    kept = rerank.RankedChoice(policy, env, ranker, gate_cm=1e6).act(env.observation)
    assert (kept.point_index, kept.leg) == (pick.point_index, pick.leg)
    assert chooser.stats()["acts"] == 1
    other = env.observation
    env.step(pcpolicy.spaces.encode_action(pick, env.config.legs))
    with pytest.raises(ValueError, match="current state"):
        chooser.act(other)
    with pytest.raises(ValueError, match="gate_cm"):
        rerank.RankedChoice(policy, env, ranker, gate_cm=-1)
    assert rerank.RankedChoice(policy, env, [ranker, ranker]).stats()["members"] == 2
    env.close()


def test_collect_fit_and_eval_with_a_ranker_from_the_command_line(tmp_path, capsys):
    data, ranker = tmp_path / "labels.npz", tmp_path / "ranker.pt"
    assert rerank.main(["collect", "--task", "box-push-fixed", "--fidelity", "proxy", "--episodes", "1",
                        "--seed", "2", "--pairs", "2", "--jitter-runs", "1", "--out", str(data)]) == 0
    labels = rerank.load_labels([data])
    assert len(labels["episode"]) >= 1 and labels["motion_scale_m"] == pytest.approx(0.12)
    assert labels["cand_valid"][:, :2].all() and np.isfinite(labels["cand_flow"][labels["cand_valid"]]).all()
    assert (labels["cand_next_options"][labels["cand_valid"]] >= 0).all()
    assert np.isfinite(labels["tilt_before"]).all() and np.isfinite(labels["cand_tilt"][labels["cand_valid"]]).all()
    valid = labels["cand_valid"]
    assert labels["cand_jitter_flow"].shape == labels["cand_flow"].shape + (1,)
    assert np.isfinite(labels["cand_jitter_flow"][valid]).all() and np.isfinite(labels["cand_jitter_tilt"][valid]).all()
    assert rerank.main(["fit", "--data", str(data), "--epochs", "2", "--folds", "0", "--members", "2",
                        "--flip-penalty", "0.1", "--robust", "--out", str(ranker)]) == 0
    members = rerank.load_rankers(ranker)
    assert len(members) == 2 and members[0].provenance["data"] == [str(data)]
    assert members[0].provenance["flip_penalty_m"] == 0.1 and members[0].provenance["robust"] is True
    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-push-fixed", "--method", "ours", "--fidelity", "proxy", "--episodes", "1",
                          "--seed", "2", "--rerank", str(ranker), "--json", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["rerank"]["acts"] >= 1 and result["rerank"]["members"] == 2 and result["reach_filter"] is True
    assert "(reranked ranker)" in method_label(result)
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-push-fixed", "--method", "ours", "--rerank", "bundled"])  # none ships for it
    with pytest.raises(SystemExit):
        evaluate.main(["--task", "box-push-fixed", "--method", "planning", "--rerank", str(ranker)])
