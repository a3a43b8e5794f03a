"""The reach grid: the controller's reach test tabulated at one stand, and the map constraint built on it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch

import legctl
import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.executor import foot_centre_targets
from legmanip.reach_map import ReachGrid, ReachMapConstraint, reach_constraint
from legmanip.tip_shield import TipShieldConstraint

CELL = 0.02
LOW, HIGH = (0.1, -0.25, -0.30), (0.5, 0.25, -0.10)
STANDOFF, PRECONTACT = 0.02, 0.04  # one and two cells: every point tested below lies on a cell centre


@pytest.fixture(scope="module")
def stand():
    """(executor, legctl state) of a box-push-fixed episode's stand after reset, proxy, the level stance and a
    5 cm crouch allowed."""
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy", legs=("FL", "FR"),
                                executor_overrides=(("reach_crouch_m", 0.05),)))
    env.reset(seed=0)
    state = env.robot_state()
    executor = env.executor
    env.close()
    return executor, state


@pytest.fixture(scope="module")
def grid(stand):
    executor, state = stand
    return ReachGrid.build(executor.model, executor.controller_config, state, ("FL", "FR"), low_m=LOW, high_m=HIGH,
                           resolution_m=CELL)


def _constraint(grid, stand, inner=None):
    executor, _ = stand
    assert executor.controller_config.precontact_offset == PRECONTACT
    return ReachMapConstraint(grid, standoff_m=STANDOFF, precontact_offset_m=PRECONTACT,
                              motion_scale_m=executor.config.motion_scale_m, inner=inner)


def _cells(rng, n):
    """n cell centres of the grid, each two cells inside its x range (room for the standoff and pre-contact)."""
    index = rng.integers([3, 0, 0], [int(round((HIGH[0] - LOW[0]) / CELL)) + 1, 26, 11], size=(n, 3))
    return np.asarray(LOW) + CELL * index


def test_on_cell_centres_the_mask_is_the_controllers_reach_test(grid, stand):
    executor, state = stand
    rng = np.random.default_rng(0)
    points = _cells(rng, 200)
    axes = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    motions = np.stack([axes[rng.integers(0, 4, len(points))], axes[rng.integers(0, 4, len(points))]], axis=1)
    motions = motions * 0.25  # (N, L, 3): pushes of 3 cm along a grid axis, so each pre-contact is a centre too
    allowed = _constraint(grid, stand)({"object_points": torch.as_tensor(points[None])},
                                       torch.as_tensor(motions[None]))[1][0].numpy()
    scale = executor.config.motion_scale_m
    for leg_index, leg in enumerate(grid.legs):
        pushes = motions[:, leg_index] * scale
        targets = foot_centre_targets(points, pushes, STANDOFF)
        expected = legctl.reachable_contacts(executor.model, executor.controller_config, state, leg, targets, pushes)
        precontacts = targets - PRECONTACT * pushes / np.linalg.norm(pushes, axis=1, keepdims=True)
        inside = np.all([(p >= np.asarray(LOW) - 1e-9) & (p <= np.asarray(HIGH) + 1e-9)
                         for p in (targets, precontacts)], axis=(0, 2))  # outside the grid counts as out of reach
        assert inside.sum() > 100
        assert np.array_equal(allowed[inside, leg_index], expected[inside]), leg
        assert 20 < expected[inside].sum() < inside.sum() - 20  # both answers are well represented
    assert grid.reached.shape[:2] == (2, 3)  # two legs, three crouch levels
    assert (grid.reached[:, 1:].sum() > grid.reached[:, 0].sum())  # a crouch reaches further down and ahead


def test_with_a_push_reach_the_mask_is_still_the_controllers_test(grid, stand):
    """legctl's push_reach adds a point past the foot target along the push; the mask asks the grid for it too."""
    executor, state = stand
    push_reach = 0.02  # one cell: the added point lies on a cell centre
    asking = dataclasses.replace(executor.controller_config, push_reach=push_reach)
    rng = np.random.default_rng(3)
    points = _cells(rng, 200)
    axes = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    motions = 0.25 * np.stack([axes[rng.integers(0, 4, len(points))], axes[rng.integers(0, 4, len(points))]], axis=1)
    constraint = ReachMapConstraint(grid, standoff_m=STANDOFF, precontact_offset_m=PRECONTACT,
                                    motion_scale_m=executor.config.motion_scale_m, push_reach_m=push_reach)
    allowed = constraint({"object_points": torch.as_tensor(points[None])}, torch.as_tensor(motions[None]))[1][0]
    plain = _constraint(grid, stand)({"object_points": torch.as_tensor(points[None])},
                                     torch.as_tensor(motions[None]))[1][0]
    assert not (allowed & ~plain).any() and (plain & ~allowed).any()  # it only takes pairs away
    for leg_index, leg in enumerate(grid.legs):
        pushes = motions[:, leg_index] * executor.config.motion_scale_m
        direction = pushes / np.linalg.norm(pushes, axis=1, keepdims=True)
        targets = foot_centre_targets(points, pushes, STANDOFF)
        expected = legctl.reachable_contacts(executor.model, asking, state, leg, targets, pushes)
        inside = np.all([(p >= np.asarray(LOW) - 1e-9) & (p <= np.asarray(HIGH) + 1e-9)
                         for p in (targets, targets - PRECONTACT * direction, targets + push_reach * direction)],
                        axis=(0, 2))
        assert inside.sum() > 100
        assert np.array_equal(allowed[inside, leg_index].numpy(), expected[inside]), leg
    assert constraint.settings()["push_reach_m"] == push_reach
    with pytest.raises(ValueError, match="push_reach_m"):
        ReachMapConstraint(grid, standoff_m=0.0, precontact_offset_m=0.04, motion_scale_m=0.12, push_reach_m=-0.01)


def test_points_outside_the_grid_are_unreachable_and_an_empty_mask_falls_back(grid, stand):
    constraint = _constraint(grid, stand)
    points = torch.full((2, 5, 3), 2.0, dtype=torch.float64)
    points[1] = torch.as_tensor(_cells(np.random.default_rng(1), 5))
    motion = torch.full((2, 5, 2, 3), 0.3, dtype=torch.float64)
    assert not grid.reaches(points[:, :, None, :].expand(2, 5, 2, 3))[0].any()
    returned, allowed = constraint({"object_points": points}, motion)
    assert returned is motion
    assert allowed[0].all()  # nothing reachable: every pair stays allowed, the rollout's true test gives up
    assert constraint.calls == 2 and constraint.fallbacks == 1


def test_inside_the_tip_shield_the_shields_motions_are_tested_and_both_masks_hold(grid, stand):
    shield = TipShieldConstraint()
    constraint = _constraint(grid, stand, inner=shield)
    rng = np.random.default_rng(2)
    points = torch.as_tensor(rng.uniform([0.27, -0.03, -0.28], [0.33, 0.03, -0.22], size=(1, 64, 3)))
    flow = torch.zeros_like(points) + torch.tensor([0.15, 0.0, 0.0], dtype=torch.float64)  # face up: shielded
    motion = torch.as_tensor(rng.uniform(-1, 1, size=(1, 64, 2, 3)))
    observations = {"object_points": points, "goal_flow": flow}
    shielded, shield_allowed = shield(observations, motion)
    returned, allowed = constraint(observations, motion)
    assert torch.equal(returned, shielded) and torch.all(returned[..., 2] == 0)
    assert not (allowed & ~shield_allowed).any()
    alone = _constraint(grid, stand)({"object_points": points}, shielded)[1]
    assert torch.equal(allowed, alone & shield_allowed)
    assert constraint.settings()["inner"] == shield.settings()


def test_a_saved_grid_reads_back_equal_and_bad_grids_are_named(grid, stand, tmp_path):
    grid.save(tmp_path / "grid.npz")
    back = ReachGrid.load(tmp_path / "grid.npz")
    assert back.legs == grid.legs and back.resolution_m == grid.resolution_m
    assert np.array_equal(back.reached, grid.reached) and np.array_equal(back.origin_m, grid.origin_m)
    assert back.settings() == grid.settings()
    with pytest.raises(ValueError, match="reached must be bool"):
        dataclasses.replace(grid, reached=grid.reached[0])
    with pytest.raises(ValueError, match="resolution_m"):
        dataclasses.replace(grid, resolution_m=float("nan"))
    executor, state = stand
    with pytest.raises(ValueError, match="high > low"):
        ReachGrid.build(executor.model, executor.controller_config, state, ("FL",), low_m=HIGH, high_m=LOW)
    with pytest.raises(ValueError, match=r"points must be \(\.\.\., 2, 3\)"):
        grid.reaches(torch.zeros(4, 3))
    with pytest.raises(ValueError, match="finite"):
        grid.reaches(torch.full((4, 2, 3), float("nan")))
    np.savez(tmp_path / "other.npz", legs=np.array(grid.legs))
    with pytest.raises(ValueError, match="other.npz is not a reach grid"):
        ReachGrid.load(tmp_path / "other.npz")
    with pytest.raises(ValueError, match=r"tabulates legs \('FL', 'FR'\), the policy's are \('FL',\)"):
        reach_constraint(grid, executor, legs=("FL",))
    with pytest.raises(ValueError, match="standoff_m"):
        ReachMapConstraint(grid, standoff_m=-0.01, precontact_offset_m=0.04, motion_scale_m=0.12)
    with pytest.raises(ValueError, match="motion_scale_m"):
        ReachMapConstraint(grid, standoff_m=0.0, precontact_offset_m=0.04, motion_scale_m=0.0)


def test_training_with_the_mask_builds_the_grid_once_records_it_and_resume_needs_it(tmp_path, capsys):
    import json

    from legmanip import train

    out = tmp_path / "run"
    args = ["--task", "box-push-fixed", "--method", "ours", "--steps", "4", "--learning-starts", "2", "--n-envs",
            "1", "--seed", "0", "--out", str(out), "--checkpoint-every", "2", "--buffer-size", "8", "--no-progress"]
    assert train.main([*args, "--reach-mask", "0.05"]) == 0
    config = json.loads((out / "train_config.json").read_text())
    assert config["reach_mask_m"] == 0.05
    grid = ReachGrid.load(out / "reach_grid.npz")
    assert grid.resolution_m == 0.05 and grid.legs == ("FL", "FR") and grid.reached.any()
    assert "reach grid" in capsys.readouterr().err
    with pytest.raises(SystemExit, match="reach_mask"):
        train.main([*args[:5], "6", *args[6:], "--resume"])
    assert train.main([*args[:5], "6", *args[6:], "--resume", "--reach-mask", "0.05"]) == 0
    captured = capsys.readouterr()
    assert "reach grid" not in captured.err  # read back, not rebuilt
    assert json.loads(captured.out.strip().splitlines()[-1])["env_steps"] == 6
    for method, bad in (("random-location", "0.05"), ("flow", "0.05"), ("ours", "0"), ("ours", "nan")):
        with pytest.raises(SystemExit):
            train.main([*args[:3], method, *args[4:], "--out", str(tmp_path / "bad"), "--reach-mask", bad])
        assert "--reach-mask" in capsys.readouterr().err


class _StandEnv:
    """An env stand-in for the acting stack: the fixture's executor, every pair reachable by the true test."""

    def __init__(self, executor):
        self.executor = executor

    def reachable_actions(self, leg, point_indices, motions):
        return np.ones(len(point_indices), dtype=bool)


def _far_and_near_observation(n):
    """A cloud spread from 20 to 60 cm ahead (z from the ground at -0.28 m): the far part is out of reach."""
    rng = np.random.default_rng(4)
    points = rng.uniform([0.2, -0.05, -0.28], [0.6, 0.05, -0.20], size=(n, 3))
    background = rng.uniform([0.2, -0.3, -0.29], [0.6, 0.3, -0.28], size=(n, 3))
    return pcpolicy.Observation(object_points=points.astype(np.float32),
                                background_points=background.astype(np.float32),
                                goal_flow=np.tile(np.float32([0.15, 0.0, 0.0]), (n, 1)))


def test_acting_under_the_mask_ranks_only_the_pairs_it_allows_with_or_without_the_shield(grid, stand):
    from legmanip.evaluate import acting_stack
    from legmanip.reach_filter import ReachabilityFilter, scored_maps
    from legmanip.reach_map import ReachMasked

    executor, _ = stand
    n = 64
    policy = pcpolicy.Policy.create(pcpolicy.HybridTD3Config(legs=("FL", "FR"), n_object=n, n_background=n), seed=0)
    observation = _far_and_near_observation(n)
    env = _StandEnv(executor)
    stack = acting_stack(policy, "ours", env, tip_shield=False, reach_filter=True, reach_grid=grid)
    assert isinstance(stack.policy, ReachabilityFilter) and isinstance(stack.policy.policy, ReachMasked)
    scores, motions = scored_maps(stack.policy.policy, observation)
    tensors = {"object_points": torch.tensor(observation.object_points[None], dtype=torch.float64)}
    allowed = stack.reach_mask(tensors, torch.as_tensor(motions[None]))[1][0].numpy()
    assert 0 < allowed.sum() < allowed.size  # the far points are ruled out, the near ones not
    np.testing.assert_array_equal(np.isfinite(scores), allowed)
    np.testing.assert_array_equal(scores[allowed], policy.maps(observation)[0][allowed])  # the critic's own values
    action = stack.policy.act(observation)
    assert allowed[action.point_index, policy.legs.index(action.leg)]
    np.testing.assert_array_equal(stack.scorer.critic_map(observation), scores)
    # under the shield too: the shield's copy scores under the mask around the shield's constraint
    shielded = acting_stack(policy, "ours", env, tip_shield=True, reach_filter=True, reach_grid=grid)
    assert shielded.shield.policy.map_constraint is shielded.reach_mask
    assert shielded.reach_mask.inner is shielded.shield.constraint
    shielded.policy.act(observation)
    assert shielded.shield.stats()["acts"] == 1 and shielded.reach_mask.calls >= 1
    with pytest.raises(ValueError, match="a reach mask constrains a learned critic map and motion"):
        acting_stack(pcpolicy.PlanningPolicy(legs=("FL", "FR")), "planning", env, tip_shield=False,
                     reach_filter=True, reach_grid=grid)


def test_eval_acts_under_a_saved_grid_and_records_it(grid, tmp_path, capsys):
    import json

    from legmanip import evaluate, report

    grid.save(tmp_path / "grid.npz")
    out = tmp_path / "eval.json"
    assert evaluate.main(["--task", "box-push-fixed", "--method", "ours", "--fidelity", "proxy", "--episodes", "1",
                          "--json", "--out", str(out), "--reach-mask", str(tmp_path / "grid.npz")]) == 0
    result = json.loads(out.read_text())
    mask = result["reach_mask"]
    assert mask["grid_file"] == str(tmp_path / "grid.npz") and len(mask["grid_sha256"]) == 64
    assert mask["observations"] >= result["mean_steps"] and mask["grid"]["resolution_m"] == CELL
    assert mask["standoff_m"] == result["executor"]["contact_standoff_m"]
    assert "(reach mask)" in report.method_label(result)
    # a method without a learned critic map and motion, or a missing grid file, is refused before any episode
    for method, grid_file, message in (("flow", tmp_path / "grid.npz", "--reach-mask constrains a learned critic map"),
                                       ("ours", tmp_path / "none.npz", "no grid file")):
        with pytest.raises(SystemExit):
            evaluate.main(["--task", "box-push-fixed", "--method", method, "--reach-mask", str(grid_file)])
        assert message in capsys.readouterr().err
