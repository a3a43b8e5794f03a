"""The map-constraint plug-in point (`--map-constraint MODULE:FACTORY`) and the push line it ships as an example:
a plugged-in constraint rules pairs out when eval acts and when train learns, is recorded, and bad specs are named."""

from __future__ import annotations

import json
import sys
import types

import numpy as np
import pytest
import torch

import pcpolicy
from legmanip import evaluate, train
from legmanip.map_constraints import ConstrainedPolicy, load_map_constraint, parse_constraint_settings
from legmanip.push_line import PushLineConstraint
from legmanip.reach_filter import ReachabilityFilter
from pcpolicy.spaces import OBJECT_POINTS

N = 64


class AllReachable:
    def reachable_actions(self, leg, point_indices, motions):
        return np.ones(len(point_indices), dtype=bool)


class FirstHalf:
    """Allows the first half of the object points (every leg); counts its calls and the largest batch it saw."""

    def __init__(self, share: float = 0.5):
        self.share = share
        self.calls = 0
        self.largest_batch = 0

    def settings(self):
        return {"share": self.share}

    def stats(self):
        return {"calls": self.calls}

    def __call__(self, observations, motion):
        self.calls += 1
        self.largest_batch = max(self.largest_batch, motion.shape[0])
        allowed = torch.zeros(motion.shape[:-1], dtype=torch.bool)
        allowed[:, : max(1, int(self.share * motion.shape[1]))] = True
        return motion, allowed


@pytest.fixture
def plugin(monkeypatch):
    """A module `plugged_constraints` holding FirstHalf, importable as any user's module would be; the instances
    its factory made are kept in `made`."""
    module = types.ModuleType("plugged_constraints")
    module.made = []

    def first_half(**settings):
        module.made.append(FirstHalf(**settings))
        return module.made[-1]

    module.first_half = first_half
    module.not_callable = 3
    module.returns_number = lambda: 3
    monkeypatch.setitem(sys.modules, "plugged_constraints", module)
    return module


@pytest.fixture(scope="module")
def policy():
    return pcpolicy.Policy.create(pcpolicy.HybridTD3Config(legs=("FL", "FR"), n_object=N, n_background=N), seed=0)


def _observation() -> pcpolicy.Observation:
    rng = np.random.default_rng(0)
    points = rng.uniform([0.27, -0.03, -0.28], [0.33, 0.03, -0.22], size=(N, 3))
    background = rng.uniform([0.2, -0.3, -0.29], [0.6, 0.3, -0.28], size=(N, 3))
    return pcpolicy.Observation(object_points=points.astype(np.float32),
                                background_points=background.astype(np.float32),
                                goal_flow=np.tile(np.float32([0.15, 0.0, 0.0]), (N, 1)))


def test_push_line_allows_pushes_whose_line_passes_near_the_centroid_heading_toward_it():
    # a 6 x 6 cm square of points around (0.3, 0); every push along +x
    xs, ys = np.meshgrid(np.linspace(0.27, 0.33, 7), np.linspace(-0.03, 0.03, 7))
    points = np.stack([xs.ravel(), ys.ravel(), np.full(xs.size, -0.25)], axis=-1)
    observations = {OBJECT_POINTS: torch.as_tensor(points[None], dtype=torch.float32)}
    motion = torch.zeros(1, len(points), 2, 3)
    motion[..., 0] = 0.5
    constraint = PushLineConstraint(max_offset_m=0.015)
    constrained, allowed = constraint(observations, motion)
    assert torch.equal(constrained, motion)
    expected = (np.abs(points[:, 1]) <= 0.015 + 1e-6) & (points[:, 0] < 0.3 - 1e-6)  # on the line, behind the middle
    np.testing.assert_array_equal(allowed[0, :, 0].numpy(), expected)
    np.testing.assert_array_equal(allowed[0, :, 1].numpy(), expected)
    assert constraint.stats() == {"observations": 1, "fallbacks": 0}
    # pushes that all head away from the middle: nothing on a line toward it, so every pair is kept and counted
    outward = torch.zeros_like(motion)
    outward[..., :2] = torch.as_tensor(points[:, None, :2] - [0.3, 0.0], dtype=torch.float32)
    _, kept = constraint(observations, outward)
    assert bool(kept.all()) and constraint.stats() == {"observations": 2, "fallbacks": 1}
    for bad in (0.0, -0.01, float("nan")):
        with pytest.raises(ValueError, match="max_offset_m"):
            PushLineConstraint(max_offset_m=bad)


def test_specs_and_settings_load_the_constraint_and_bad_ones_are_named(plugin):
    assert parse_constraint_settings(["max_offset_m=0.02", "name=line", "flag=True"]) == {
        "max_offset_m": 0.02, "name": "line", "flag": True}
    for bad, match in ((["0.02"], "NAME=VALUE"), (["a b=1"], "identifier"), (["x=1", "x=2"], "twice")):
        with pytest.raises(ValueError, match=match):
            parse_constraint_settings(bad)
    line = load_map_constraint("legmanip.push_line:PushLineConstraint", {"max_offset_m": 0.02})
    assert isinstance(line, PushLineConstraint) and line.max_offset_m == 0.02
    assert load_map_constraint("plugged_constraints:first_half", {"share": 0.25}).share == 0.25
    for spec, error, match in (("legmanip.push_line", ValueError, "MODULE:FACTORY"),
                               ("no_such_module_here:f", ImportError, "does not import"),
                               ("plugged_constraints:missing", AttributeError, "no 'missing'"),
                               ("plugged_constraints:not_callable", TypeError, "not callable"),
                               ("plugged_constraints:returns_number", TypeError, "returned a int")):
        with pytest.raises(error, match=match):
            load_map_constraint(spec)
    with pytest.raises(TypeError, match="refused its settings"):
        load_map_constraint("plugged_constraints:first_half", {"width": 1})


def test_the_acting_stack_ranks_only_the_pairs_a_plugged_in_constraint_allows(policy):
    observation = _observation()
    constraint = FirstHalf()
    stack = evaluate.acting_stack(policy, "ours", AllReachable(), tip_shield=False, reach_filter=True,
                                  map_constraint=constraint)
    assert isinstance(stack.policy, ReachabilityFilter) and isinstance(stack.policy.policy, ConstrainedPolicy)
    scores = stack.scorer.critic_map(observation)
    assert np.all(np.isneginf(scores[N // 2:])) and np.all(np.isfinite(scores[: N // 2]))
    assert stack.policy.act(observation).point_index < N // 2
    assert policy.map_constraint is None  # the caller's policy is not changed
    # with the tip shield: the plugged-in constraint first, then the shield's, on the shield's copy
    shielded = evaluate.acting_stack(policy, "ours", AllReachable(), tip_shield=True, reach_filter=False,
                                     map_constraint=constraint)
    chained = shielded.shield.policy.map_constraint
    assert isinstance(chained, pcpolicy.ChainedMapConstraint)
    assert chained.constraints == (constraint, shielded.shield.constraint)
    assert shielded.policy.act(observation).point_index < N // 2
    with pytest.raises(ValueError, match="a map constraint constrains"):
        evaluate.acting_stack(pcpolicy.PlanningPolicy(legs=("FL", "FR")), "planning", AllReachable(),
                              tip_shield=False, reach_filter=False, map_constraint=constraint)


def test_eval_acts_under_the_constraint_and_records_it(plugin, tmp_path, capsys):
    out = tmp_path / "eval.json"
    common = ["--task", "box-push-fixed", "--fidelity", "proxy", "--episodes", "1", "--json"]
    assert evaluate.main([*common, "--method", "ours", "--out", str(out),
                          "--map-constraint", "plugged_constraints:first_half",
                          "--map-constraint-set", "share=0.25"]) == 0
    result = json.loads(out.read_text())
    record = result["map_constraint"]
    assert record["spec"] == "plugged_constraints:first_half" and record["settings"] == {"share": 0.25}
    assert record["constraint_settings"] == {"share": 0.25}
    assert record["constraint_stats"]["calls"] >= result["mean_steps"] >= 1  # one call per decision at least
    capsys.readouterr()
    for extra, message in ((["--method", "ours", "--map-constraint-set", "share=1"], "needs --map-constraint"),
                           (["--method", "planning", "--map-constraint", "plugged_constraints:first_half"],
                            "not planning"),
                           (["--method", "ours", "--map-constraint", "plugged_constraints:nothing"], "no 'nothing'")):
        with pytest.raises(SystemExit):
            evaluate.main([*common, *extra])
        assert message in capsys.readouterr().err


def test_training_under_a_plugged_in_constraint_uses_it_everywhere_records_it_and_resume_needs_it(plugin, tmp_path,
                                                                                                 capsys):
    out = tmp_path / "run"
    args = ["--task", "box-push-fixed", "--method", "ours", "--steps", "4", "--learning-starts", "2", "--n-envs",
            "1", "--seed", "0", "--out", str(out), "--checkpoint-every", "2", "--buffer-size", "8", "--no-progress",
            "--eval-every", "4", "--eval-episodes", "1",
            "--map-constraint", "plugged_constraints:first_half", "--map-constraint-set", "share=0.5"]
    assert train.main(args) == 0
    constraint = plugin.made[-1]
    # the rollout scored single observations under it, the TD target and the actor loss whole batches
    assert constraint.calls > 0 and constraint.largest_batch > 1
    config = json.loads((out / "train_config.json").read_text())
    assert config["map_constraint"] == {"spec": "plugged_constraints:first_half", "settings": {"share": 0.5},
                                        "constraint_settings": {"share": 0.5}}
    evaluation = json.loads((out / "evals.jsonl").read_text().splitlines()[0])  # the periodic eval records it too
    assert evaluation["map_constraint"] == config["map_constraint"]
    model = pcpolicy.HybridTD3.load_training_state(out / "checkpoint", None)
    stored = model.replay_buffer.actions[2: model.replay_buffer.pos, 0, 0]  # after the random warm-up steps
    assert np.all(stored < model.config.n_object // 2)
    with pytest.raises(SystemExit, match="map_constraint"):
        train.main([*args[:5], "6", *args[6:-4], "--resume"])
    with pytest.raises(SystemExit, match="map_constraint"):
        train.main([*args[:5], "6", *args[6:-1], "share=0.25", "--resume"])
    assert train.main([*args[:5], "6", *args[6:], "--resume"]) == 0
    assert json.loads(capsys.readouterr().out.strip().splitlines()[-1])["env_steps"] == 6
    with pytest.raises(SystemExit):
        train.main([*args[:3], "random-location", *args[4:]])
    assert "--map-constraint constrains" in capsys.readouterr().err
