"""`legmanip train` on a tiny budget: it learns from the environment, checkpoints, and resumes without loss."""

import hashlib
import json

import numpy as np
import pytest
import torch

import pcpolicy
from legmanip import evaluate, train
from legmanip.executor import ExecutorConfig


def _train(out, steps, *extra):
    args = ["--task", "box-push-fixed", "--method", "ours-left-leg", "--steps", str(steps), "--learning-starts", "3",
            "--n-envs", "1", "--seed", "0", "--out", str(out), "--checkpoint-every", "2", "--buffer-size", "8",
            "--no-progress", *extra]
    assert train.main(args) == 0


def _assert_refused(tmp_path, capsys, flag, values):
    """Each value of `flag` is refused before training, with a message naming the flag."""
    for bad in values:
        with pytest.raises(SystemExit):
            train.main(["--task", "box-push-fixed", "--steps", "2", "--out", str(tmp_path / "bad"), f"{flag}={bad}"])
        assert f"{flag} must be" in capsys.readouterr().err


def test_training_checkpoints_and_resumes_without_loss(tmp_path, capsys):
    out = tmp_path / "run"
    _train(out, 4)
    first = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert first["env_steps"] == 4
    config = json.loads((out / "train_config.json").read_text())
    assert config["task"] == "box-push-fixed" and config["seed"] == 0 and "legctl" in config["legmanip"]
    checkpoint = out / "checkpoint"
    saved = pcpolicy.HybridTD3.load_training_state(checkpoint, env=None)
    assert saved.num_timesteps == 4 and saved.replay_buffer.size() == 4
    # Every checkpoint's policy is kept beside the latest training state.
    assert sorted(p.name for p in (out / "policies").glob("*.pt")) == ["policy_0000002.pt", "policy_0000004.pt"]
    critic_before = {k: v.clone() for k, v in saved.policy.critic.state_dict().items()}

    progress = out / "tb" / "progress.csv"
    progress.write_text(progress.read_text() + "rows,of,the,first,run\n")

    # Resume to 6 steps: counters continue, the buffer keeps the first four transitions, updates change the critic.
    _train(out, 6, "--resume")
    second = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert second["env_steps"] == 6
    resumed = pcpolicy.HybridTD3.load_training_state(checkpoint, env=None)
    assert resumed.num_timesteps == 6 and resumed.replay_buffer.size() == 6
    assert any(not torch.equal(critic_before[k], v) for k, v in resumed.policy.critic.state_dict().items())
    # Both runs' logs are kept: the resumed run does not truncate the first one's rows.
    assert "rows,of,the,first,run" in (out / "tb" / "progress.1.csv").read_text()
    assert json.loads((out / "resumes.jsonl").read_text())["at_steps"] == 4
    # The exported policy is what eval loads.
    policy = pcpolicy.Policy.from_checkpoint(out / "policy.pt")
    assert policy.legs == ("FL",)


def test_resume_in_another_environment_is_refused_naming_the_settings(tmp_path, capsys):
    out = tmp_path / "run"
    _train(out, 2)
    before = (out / "checkpoint" / "model.zip").read_bytes()
    with pytest.raises(SystemExit, match=r"executor\.approach_clearance_m: 0\.0 -> 0\.035"):
        _train(out, 4, "--resume", "--executor", "approach_clearance_m=0.035")
    with pytest.raises(SystemExit, match=r"proxy_dt: 0\.002 -> 0\.001"):
        _train(out, 4, "--resume", "--proxy-dt", "0.001")
    with pytest.raises(SystemExit, match=r"task_overrides: None -> \{'object_friction': 1\.0\}"):
        _train(out, 4, "--resume", "--task-set", "object_friction=1.0")
    # Nothing was trained or overwritten by the refused resumes, and the run's own settings still continue it.
    assert (out / "checkpoint" / "model.zip").read_bytes() == before
    assert not (out / "resumes.jsonl").exists()
    _train(out, 4, "--resume")
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env_steps"] == 4
    # Task settings are recorded and must be passed again to continue.
    changed = tmp_path / "changed"
    _train(changed, 2, "--task-set", "object_friction=0.7")
    assert json.loads((changed / "train_config.json").read_text())["task_overrides"] == {"object_friction": 0.7}
    with pytest.raises(SystemExit, match=r"task_overrides: \{'object_friction': 0\.7\} -> None"):
        _train(changed, 3, "--resume")
    _train(changed, 3, "--resume", "--task-set", "object_friction=0.7")
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env_steps"] == 3


def test_reach_filter_trains_and_refuses_the_random_location_baseline(tmp_path, capsys):
    _train(tmp_path / "filtered", 5, "--reach-filter")
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env_steps"] == 5
    with pytest.raises(SystemExit, match="ranks locations"):
        train.main(["--task", "box-push-fixed", "--method", "random-location", "--steps", "2", "--n-envs", "1",
                    "--out", str(tmp_path / "random"), "--reach-filter", "--no-progress"])


def test_unknown_method_is_refused(tmp_path):
    with pytest.raises(SystemExit):
        train.main(["--task", "box-push-fixed", "--method", "magic", "--steps", "2", "--out", str(tmp_path)])


def test_init_from_starts_a_fresh_run_from_a_trained_policy(tmp_path, capsys):
    _train(tmp_path / "base", 2)
    base = tmp_path / "base" / "policy.pt"
    # Fewer steps than learning starts: no update, so the exported networks are the ones it started from.
    _train(tmp_path / "tuned", 2, "--seed", "1", "--init-from", str(base))
    capsys.readouterr()
    tuned = pcpolicy.Policy.from_checkpoint(tmp_path / "tuned" / "policy.pt")
    started = pcpolicy.Policy.from_checkpoint(base)
    for key, value in started.critic.state_dict().items():
        assert torch.equal(value, tuned.critic.state_dict()[key])
    config = json.loads((tmp_path / "tuned" / "train_config.json").read_text())
    assert config["init_from"]["path"] == str(base) and len(config["init_from"]["sha256"]) == 64
    # The left-leg-only ablation starts from a two-leg policy's front-left leg; a leg the policy lacks is refused.
    two_legs = tmp_path / "two_legs.pt"
    pcpolicy.Policy.create(pcpolicy.default_config(legs=("FL", "FR"), n_object=400, n_background=400)).save(two_legs)
    _train(tmp_path / "left", 2, "--init-from", str(two_legs), "--lateral-offset", "-0.2", "-0.1")
    capsys.readouterr()
    left = pcpolicy.Policy.from_checkpoint(tmp_path / "left" / "policy.pt")
    source = pcpolicy.Policy.from_checkpoint(two_legs)
    assert left.legs == ("FL",)
    head = f"head.{len(source.actor.head) - 1}.weight"
    assert torch.equal(left.actor.state_dict()[head], source.actor.state_dict()[head][:3])  # FL's motion rows
    config = json.loads((tmp_path / "left" / "train_config.json").read_text())
    assert config["lateral_offset_m"] == [-0.2, -0.1]
    with pytest.raises(ValueError, match="no \\['FR'\\]"):
        train.main(["--task", "box-push-fixed", "--method", "ours", "--steps", "2", "--learning-starts", "3",
                    "--n-envs", "1", "--out", str(tmp_path / "refused"), "--buffer-size", "8", "--no-progress",
                    "--init-from", str(base)])


def test_learning_rate_sets_a_fresh_runs_step_size_is_recorded_and_bad_rates_are_refused(tmp_path, capsys):
    out = tmp_path / "slow"
    _train(out, 2, "--learning-rate", "3e-5")
    config = json.loads((out / "train_config.json").read_text())
    assert config["learning_rate"] == 3e-5
    model = pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None)
    assert model.config.learning_rate == 3e-5
    assert {group["lr"] for group in model.actor.optimizer.param_groups} == {3e-5}
    assert {group["lr"] for group in model.critic.optimizer.param_groups} == {3e-5}
    # a resume keeps the rate it saved, and says so when asked for another
    _train(out, 4, "--resume", "--learning-rate", "1e-3")
    assert "keeps 3e-05" in capsys.readouterr().err
    assert pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None).config.learning_rate == 3e-5
    _train(tmp_path / "default", 2)
    assert json.loads((tmp_path / "default" / "train_config.json").read_text())["learning_rate"] == 1e-4
    _assert_refused(tmp_path, capsys, "--learning-rate", ("0", "-1e-4", "nan", "2"))


def test_planning_prior_fills_its_share_of_the_rollout_and_is_recorded(tmp_path, capsys):
    out = tmp_path / "prior"
    _train(out, 4, "--prior", "planning", "--prior-fraction", "1.0", "--prior-bc-weight", "0.5",
           "--prior-margin-weight", "1.0")
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env_steps"] == 4
    config = json.loads((out / "train_config.json").read_text())
    assert config["prior"] == "planning" and config["prior_fraction"] == 1.0 and config["prior_bc_weight"] == 0.5
    assert config["prior_margin_weight"] == 1.0 and config["prior_margin"] == 0.1
    # Every stored action is the planner's contact for its observation.
    model = pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None)
    planner = pcpolicy.PlanningPolicy(legs=model.config.legs)
    buffer = model.replay_buffer
    for t in range(buffer.pos):
        observation = pcpolicy.Observation.from_dict({k: v[t, 0] for k, v in buffer.observations.items()})
        assert int(buffer.actions[t, 0, 0]) == planner.act(observation).point_index
    assert buffer.from_prior[: buffer.pos].all()  # and marked as the prior's, for the cloning term
    for bad, message in ((["--prior-bc-weight", "1"], "needs --prior"),
                         (["--prior", "planning", "--prior-bc-weight", "-1"], "finite number >= 0"),
                         (["--prior-margin-weight", "1"], "needs --prior"),
                         (["--prior", "planning", "--prior-margin", "nan"], "--prior-margin must be")):
        with pytest.raises(SystemExit):
            train.main(["--task", "box-push-fixed", "--steps", "2", "--out", str(tmp_path / "bad"), *bad])
        assert message in capsys.readouterr().err
    with pytest.raises(SystemExit, match="ours"):
        train.main(["--task", "box-push-fixed", "--method", "flow", "--steps", "2", "--n-envs", "1",
                    "--out", str(tmp_path / "flow"), "--prior", "planning", "--no-progress"])


def test_flow_prior_acts_with_the_trained_flow_baseline_and_is_recorded(tmp_path, capsys):
    flow = evaluate.bundled_checkpoint("box-push-random", "flow")
    out = tmp_path / "flow-prior"
    _train(out, 3, "--method", "ours", "--prior", "flow", "--prior-fraction", "1.0", "--prior-checkpoint", str(flow))
    capsys.readouterr()
    config = json.loads((out / "train_config.json").read_text())
    assert config["prior"] == "flow"
    assert config["prior_checkpoint"] == {"path": str(flow), "sha256": hashlib.sha256(flow.read_bytes()).hexdigest()}
    # Every stored contact (point and leg) is the flow baseline's for its observation.
    model = pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None)
    prior = pcpolicy.FlowPolicy(pcpolicy.Policy.from_checkpoint(flow), motion_scale=ExecutorConfig().motion_scale_m)
    buffer = model.replay_buffer
    assert buffer.pos == 3
    for t in range(buffer.pos):
        observation = pcpolicy.Observation.from_dict({k: v[t, 0] for k, v in buffer.observations.items()})
        action = prior.act(observation)
        assert int(buffer.actions[t, 0, 0]) == action.point_index
        assert model.config.legs[int(buffer.actions[t, 0, 1])] == action.leg

    # A flow policy acting with a leg the trained policy lacks is refused (the bundled one acts with FL only).
    with pytest.raises(SystemExit, match="legs \\['FL'\\]"):
        train.make_prior("flow", "box-push-random", ("FR",), flow, 0, ExecutorConfig().motion_scale_m)

    # Refused before any environment starts: a task without a bundled flow policy, a checkpoint without --prior flow.
    def refused(*extra):
        train.main(["--task", "box-push-fixed", "--steps", "2", "--n-envs", "1", "--no-progress",
                    "--out", str(tmp_path / "refused"), *extra])

    with pytest.raises(SystemExit, match="no checkpoint for method 'flow'"):
        refused("--method", "ours", "--prior", "flow", "--task", "box-flip-push")
    with pytest.raises(SystemExit):
        refused("--method", "ours", "--prior", "planning", "--prior-checkpoint", str(flow))
    assert "--prior-checkpoint" in capsys.readouterr().err
    assert not (tmp_path / "refused").exists()


def test_periodic_evaluation_acts_as_legmanip_eval_does(tmp_path, capsys):
    """The training curve's evaluations run the policy behind the reachability filter, as `legmanip eval` does by
    default for a method that ranks locations, and say so."""
    out = tmp_path / "run"
    _train(out, 2, "--eval-every", "2", "--eval-episodes", "1")
    evals = [json.loads(line) for line in (out / "evals.jsonl").read_text().splitlines()]
    assert [e["steps"] for e in evals] == [2] and evals[0]["episodes"] == 1
    assert evals[0]["reach_filter"] is True
    assert 0.0 <= evals[0]["success_rate"] <= 1.0 and evals[0]["mean_steps"] >= 1


def test_low_push_prior_is_the_planner_pushing_low_and_horizontal():
    import pcpolicy
    from legmanip import train

    prior = train.make_prior("low-push", "box-flip-push", ("FL", "FR"), None, 0, 0.12)
    assert isinstance(prior, pcpolicy.PlanningPolicy) and prior.legs == ("FL", "FR")
    assert prior.contact_height == train.LOW_PUSH_HEIGHT_M == 0.03 and prior.push_down == 0.0
    assert prior.flip_lift == train.LOW_PUSH_FLIP_LIFT == 0.55
    with pytest.raises(ValueError, match="unknown prior 'lowpush'"):
        train.make_prior("lowpush", "box-flip-push", ("FL",), None, 0, 0.12)


def test_relabel_goals_stores_hindsight_transitions_beside_the_real_ones(tmp_path, capsys):
    out = tmp_path / "her"
    args = ["--task", "box-push-fixed", "--method", "ours-left-leg", "--steps", "8", "--learning-starts", "3",
            "--n-envs", "1", "--seed", "0", "--out", str(out), "--checkpoint-every", "8", "--no-progress",
            "--relabel-goals", "2"]
    assert train.main(args) == 0
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env_steps"] == 8
    assert json.loads((out / "train_config.json").read_text())["relabel_goals"] == 2
    model = pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None)
    assert model.replay_buffer.buffer_size == 8 * 3  # sized for the real transitions and two relabelled each
    # The first episode (7 steps) ended: its steps came back under the goals it reached, beside the 8 real ones.
    stored = model.replay_buffer.pos
    assert 8 < stored <= 8 + 2 * 7
    with pytest.raises(SystemExit):
        train.main([*args[:-1], "-1"])
    assert "--relabel-goals must be >= 0" in capsys.readouterr().err


def test_step_cost_lowers_every_unfinished_steps_reward_is_recorded_and_checked_on_resume(tmp_path, capsys):
    out = tmp_path / "cost"
    _train(out, 4, "--step-cost", "0.1")
    assert json.loads((out / "train_config.json").read_text())["step_cost"] == 0.1
    model = pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None)
    rewards = model.replay_buffer.rewards[: model.replay_buffer.pos].ravel()
    # an unfinished step pays the cost beside its flow (> 0); only a step that reaches the goal (< 3 cm) does not
    assert len(rewards) == 4 and all(r <= -0.1 or r > -0.03 for r in rewards), rewards
    with pytest.raises(SystemExit, match=r"step_cost: 0\.1 -> 0\.0"):
        _train(out, 6, "--resume")
    _assert_refused(tmp_path, capsys, "--step-cost", ("-0.1", "nan", "inf"))


def test_store_refusals_stores_the_filters_refused_actions_and_needs_the_reach_filter(tmp_path, capsys):
    out = tmp_path / "refusals"
    _train(out, 6, "--reach-filter", "--store-refusals", "--buffer-size", "64")
    assert json.loads((out / "train_config.json").read_text())["store_refusals"] is True
    model = pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None)
    buffer = model.replay_buffer
    stored = buffer.pos
    assert not buffer.full
    # a refused action is stored as a wasted step: back to the same observation; the 6 real steps are all there
    points = buffer.observations["object_points"]
    wasted = [bool(np.array_equal(buffer.next_observations["object_points"][r, 0], points[r, 0]))
              for r in range(stored)]
    assert stored - sum(wasted) == 6 and sum(wasted) > 0  # (seed 0 samples pairs the leg cannot reach)
    assert all(buffer.rewards[r, 0] <= -0.05 for r in range(stored) if wasted[r])  # minus the flow and the penalty
    with pytest.raises(SystemExit):
        train.main(["--task", "box-push-fixed", "--steps", "2", "--out", str(tmp_path / "bad"), "--store-refusals"])
    assert "--store-refusals stores the actions the rollout reach filter replaces" in capsys.readouterr().err
