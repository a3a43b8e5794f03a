"""The environment runs the paper's loop in proxy fidelity: observe, push at a point, the box moves."""

from __future__ import annotations

import numpy as np
import pytest

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from ptreg.metrics import rotation_error_deg


def _back_centre_index(points: np.ndarray) -> int:
    """Index of an observed point on the box's back face, near its middle (a good push point for +x)."""
    back = points[:, 0] < points[:, 0].min() + 0.01
    centre = points[back].mean(axis=0)
    candidates = np.flatnonzero(back)
    return int(candidates[np.argmin(np.linalg.norm(points[candidates] - centre, axis=1))])


@pytest.mark.parametrize("sim", ["mujoco", "pybullet"])
def test_one_forward_push_moves_the_box_toward_the_goal(sim):
    env = LegManipEnv(EnvConfig(task="box-push-fixed", sim=sim, fidelity="proxy"))
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert info["mean_flow_m"] == pytest.approx(0.15, abs=0.01)
    # Goal flow on every observed point is the commanded 15 cm forward displacement.
    np.testing.assert_allclose(np.linalg.norm(obs["goal_flow"], axis=1), 0.15, atol=0.01)

    observation = pcpolicy.Observation.from_dict(obs)
    action = pcpolicy.Action(leg="FL", point_index=_back_centre_index(observation.object_points),
                             motion=np.array([1.0, 0.0, 0.0]))
    start = env.scene.object_pose()
    obs, reward, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, ("FL",)))
    moved = env.scene.object_pose()[:3, 3] - start[:3, 3]

    assert not info["unreachable"] and not info["fell"]
    assert moved[0] > 0.04, f"the box moved only {moved} m"
    assert info["mean_flow_m"] < 0.12
    assert reward == pytest.approx(-info["mean_flow_m"])
    assert info["primitive"]["contact_error_m"] < 0.02
    assert not truncated
    env.close()


def test_bad_actions_raise_clear_errors():
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="proxy"))
    env.reset(seed=1)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(4, dtype=np.float32))
    with pytest.raises(IndexError):
        env.step(np.array([400, 0, 1, 0, 0], dtype=np.float32))
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.array([0, 0, np.nan, 0, 0], dtype=np.float32))
    env.close()


def test_unknown_fidelity_is_named():
    with pytest.raises(ValueError, match="fidelity"):
        LegManipEnv(EnvConfig(fidelity="approximate"))


def test_a_lateral_push_at_the_top_edge_flips_the_box_toward_its_goal():
    env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="proxy", legs=("FL", "FR")))
    obs, _ = env.reset(seed=1)
    observation = pcpolicy.Observation.from_dict(obs)
    points, flow = observation.object_points, observation.goal_flow
    # Push where the top goes relative to the bottom (the flip's direction), from the top edge behind it.
    top = np.flatnonzero(points[:, 2] > points[:, 2].max() - 0.01)
    bottom = points[:, 2] < points[:, 2].min() + 0.01
    side = np.sign(flow[top, 1].mean() - flow[bottom, 1].mean())
    index = int(top[np.argmin(side * points[top, 1])])
    action = pcpolicy.Action(leg="FL", point_index=index, motion=np.array([0.0, side, 0.0]))
    start = env.scene.object_pose()
    _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL", "FR")))
    end = env.scene.object_pose()
    assert not info["unreachable"] and not info["fell"]
    assert rotation_error_deg(end, start) > 60.0  # tipped over, not slid
    assert rotation_error_deg(end, env.scene.goal_pose) < 30.0  # onto the goal's side
    env.close()
