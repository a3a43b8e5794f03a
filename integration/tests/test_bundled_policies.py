"""The policies that ship as package data: each records how it was made, loads, and acts on a real observation."""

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
