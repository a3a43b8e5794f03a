"""The privileged lookahead ceiling: its candidates start with the filter's pick, and its CLI writes eval JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest

import pcpolicy
from legmanip import lookahead
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import acting_stack, bundled_checkpoint, make_policy, reset_to_episode, run_episodes
from legmanip.reach_filter import ReachabilityFilter
from legmanip.report import method_label


def test_candidates_start_with_the_filters_pick_are_reachable_spread_out_and_end_with_its_half_motion():
    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy", legs=("FL", "FR")))
    env.reset(seed=3)
    checkpoint = bundled_checkpoint("box-push-random", "ours")
    policy = acting_stack(make_policy("ours", "box-push-random", checkpoint, 0, env.executor_config.motion_scale_m),
                          "ours", env, tip_shield=False, reach_filter=False).policy
    candidates = lookahead.lookahead_candidates(env, policy, n_pairs=4, min_gap_m=0.02)
    pick = ReachabilityFilter(policy, env).act(env.observation)
    assert (candidates[0].leg, candidates[0].point_index) == (pick.leg, pick.point_index)
    np.testing.assert_array_equal(candidates[0].motion, pick.motion)
    assert 2 <= len(candidates) <= 5
    np.testing.assert_allclose(candidates[-1].motion, 0.5 * pick.motion)
    pairs = candidates[:-1]
    for a in pairs:
        assert env.reachable_actions(a.leg, np.array([a.point_index]), a.motion[None])[0]
    points = env.observation.object_points
    for i, a in enumerate(pairs):
        for b in pairs[:i]:
            assert np.linalg.norm(points[a.point_index] - points[b.point_index]) >= 0.02
    # With no gap the pick is not repeated: every (point, leg) pair appears once.
    ungapped = lookahead.lookahead_candidates(env, policy, n_pairs=4, min_gap_m=0.0)[:-1]
    assert len({(a.point_index, a.leg) for a in ungapped}) == len(ungapped) == 4
    with pytest.raises(ValueError, match="n_pairs"):
        lookahead.lookahead_candidates(env, policy, n_pairs=0)
    env.close()


def test_each_step_keeps_the_candidate_that_left_the_least_flow_and_the_first_is_the_policys_own(tmp_path):
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy", legs=("FL", "FR")))
    policy = acting_stack(make_policy("ours", "box-push-fixed", bundled_checkpoint("box-push-fixed", "ours"), 2,
                                      env.executor_config.motion_scale_m), "ours", env, tip_shield=False,
                          reach_filter=False).policy
    # What the policy's own pick leaves after the first step, stepped on its own.
    reset_to_episode(env, 2, 0)
    own = ReachabilityFilter(policy, env).act(env.observation)
    own_flow = env.step(pcpolicy.spaces.encode_action(own, env.config.legs))[4]["mean_flow_m"]
    heard = []
    outcomes, counts = lookahead.run_lookahead_episodes(env, policy, 1, 2, n_pairs=3, on_step=heard.append)
    assert len(heard) == counts["steps"] == outcomes[0].steps >= 1
    assert counts["candidates"] == sum(len(step.candidates) for step in heard)
    first = heard[0]
    assert (first.episode, first.step) == (0, 0) and len(first.candidates) == len(first.flows_m) >= 2
    assert (first.candidates[0].leg, first.candidates[0].point_index) == (own.leg, own.point_index)
    assert first.flows_m[0] == pytest.approx(own_flow, abs=1e-9)
    assert first.next_options is None and first.object_name.startswith("box")
    for step in heard:
        success = [f < env.task.success_mean_flow_m for f in step.flows_m]
        assert step.chosen == (success.index(True) if any(success) else int(np.argmin(step.flows_m)))
    assert outcomes[0].final_flow_m == pytest.approx(heard[-1].flows_m[heard[-1].chosen], abs=1e-12)
    for step in heard:  # a push task's goal keeps the box upright
        assert len(step.tilts_deg) == len(step.candidates) and np.isfinite(step.tilts_deg).all()
        assert 0 <= step.tilt_before_deg < lookahead.FLIP_TILT_DEG
    env.close()


def test_a_flip_penalty_ranks_a_flipped_outcome_above_a_nearer_one_still_unflipped():
    infos = [{"is_success": False, "fell": False, "mean_flow_m": flow} for flow in (0.06, 0.09, 0.12)]
    tilts = [90.0, 3.0, 80.0]  # only the second outcome brought the goal face up
    assert lookahead.least_flow(infos) == 0 and lookahead.least_flow(infos, tilts, 0.0) == 0
    assert lookahead.least_flow(infos, tilts, 0.10) == 1
    fell = [dict(infos[1], fell=True)] + infos[:1]
    assert lookahead.least_flow(fell, [3.0, 90.0], 0.10) == 1  # a fall ranks last, flipped or not
    won = infos[:2] + [dict(infos[2], is_success=True)]
    assert lookahead.least_flow(won, tilts, 0.10) == 2
    with pytest.raises(ValueError, match="one goal tilt per outcome"):
        lookahead.least_flow(infos, None, 0.10)


def test_a_chooser_that_keeps_the_policys_pick_replays_eval_and_counts_each_outcomes_next_candidates():
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy", legs=("FL", "FR")))
    policy = acting_stack(make_policy("ours", "box-push-fixed", bundled_checkpoint("box-push-fixed", "ours"), 2,
                                      env.executor_config.motion_scale_m), "ours", env, tip_shield=False,
                          reach_filter=False).policy
    [plain] = run_episodes(env, ReachabilityFilter(policy, env), 1, 2)
    heard, ended = [], []
    outcomes, counts = lookahead.run_lookahead_episodes(env, policy, 1, 2, n_pairs=2, on_step=heard.append,
                                                        choose=lambda current, candidates: 0, next_options=True,
                                                        on_episode=ended.append)
    assert ended == outcomes and counts["own_pick_kept"] == counts["steps"] == len(heard)
    assert (outcomes[0].success, outcomes[0].steps) == (plain.success, plain.steps)
    assert outcomes[0].final_flow_m == pytest.approx(plain.final_flow_m, abs=1e-9)
    for step in heard:
        assert step.chosen == 0 and len(step.next_options) == len(step.candidates)
        assert all(n >= 0 for n in step.next_options)
    with pytest.raises(ValueError, match="choose returned 9"):
        lookahead.run_lookahead_episodes(env, policy, 1, 2, n_pairs=2, choose=lambda current, candidates: 9)
    env.close()


def test_the_cli_writes_eval_json_labelled_as_privileged(tmp_path):
    out = tmp_path / "lookahead.json"
    assert lookahead.main(["--task", "box-push-fixed", "--fidelity", "proxy", "--episodes", "1", "--seed", "2",
                           "--pairs", "2", "--json", "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["episodes"] == 1 and result["lookahead"]["privileged"] is True
    assert result["lookahead"]["candidates"] >= result["lookahead"]["steps"] >= 1
    assert "privileged one-step lookahead, 2 pairs)" in method_label(result)
    assert result["lookahead"]["flip_penalty_m"] == 0.0
    flipped = dict(result, lookahead=dict(result["lookahead"], flip_penalty_m=0.1))
    assert "privileged one-step lookahead, 2 pairs, flip penalty 10 cm" in method_label(flipped)
    with pytest.raises(SystemExit):
        lookahead.main(["--task", "box-push-fixed", "--pairs", "0"])
    with pytest.raises(SystemExit):
        lookahead.main(["--task", "box-push-fixed", "--flip-penalty", "-0.1"])


def test_jittered_runs_label_each_candidate_without_changing_the_episode():
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy", legs=("FL", "FR")))
    policy = acting_stack(make_policy("ours", "box-push-fixed", bundled_checkpoint("box-push-fixed", "ours"), 2,
                                      env.executor_config.motion_scale_m), "ours", env, tip_shield=False,
                          reach_filter=False).policy
    plain, _ = lookahead.run_lookahead_episodes(env, policy, 1, 2, n_pairs=2)
    heard = []
    outcomes, counts = lookahead.run_lookahead_episodes(env, policy, 1, 2, n_pairs=2, on_step=heard.append,
                                                        jitter_runs=2)
    assert (outcomes[0].success, outcomes[0].final_flow_m, outcomes[0].steps) == (
        plain[0].success, plain[0].final_flow_m, plain[0].steps)
    assert counts["jittered_runs"] == 2 * counts["candidates"]
    for step in heard:
        assert len(step.jitter_flows_m) == len(step.jitter_tilts_deg) == len(step.candidates)
        assert all(len(runs) == 2 and np.isfinite(runs).all() for runs in step.jitter_flows_m)
    # a jittered run is near its candidate's outcome, not equal to it (the push moved)
    first = heard[0]
    gaps = np.abs(np.array(first.jitter_flows_m) - np.array(first.flows_m)[:, None])
    assert gaps.max() > 0 and np.median(gaps) < 0.02
    with pytest.raises(ValueError, match="jitter_runs"):
        lookahead.run_lookahead_episodes(env, policy, 1, 2, jitter_runs=-1)
    env.close()


def test_a_jittered_push_keeps_its_contact_and_spreads_its_length_and_direction_as_asked():
    action = pcpolicy.Action(leg="FL", point_index=7, motion=np.array([0.5, 0.0, -0.2]))
    rng = np.random.default_rng(0)
    runs = [lookahead.jittered(action, rng) for _ in range(2000)]
    assert all((r.leg, r.point_index) == ("FL", 7) for r in runs)
    motions = np.stack([r.motion for r in runs])
    lengths = np.linalg.norm(motions, axis=1) / np.linalg.norm(action.motion)
    turns = np.degrees(np.arctan2(motions[:, 1], motions[:, 0]))
    assert abs(lengths.mean() - 1) < 0.005 and abs(lengths.std() - lookahead.JITTER_SCALE_SD) < 0.005
    assert abs(turns.mean()) < 0.2 and abs(turns.std() - lookahead.JITTER_TURN_SD_DEG) < 0.2
    assert np.abs(np.stack([lookahead.jittered(pcpolicy.Action(leg="FL", point_index=0, motion=np.ones(3)), rng).motion
                            for _ in range(50)])).max() <= 1.0
    assert np.array_equal(lookahead.jittered(action, rng, scale_sd=0.0, turn_sd_deg=0.0).motion, action.motion)
    with pytest.raises(ValueError, match="spreads"):
        lookahead.jittered(action, rng, scale_sd=-0.1)
