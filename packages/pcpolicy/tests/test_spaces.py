import numpy as np
import pytest

from pcpolicy import Action, Observation, action_space, decode_action, encode_action, observation_space
from pcpolicy.spaces import validate_observation_batch
from pcpolicy.testing import PushBoxEnv


def _obs(n_object=5, n_background=4):
    rng = np.random.default_rng(0)
    return Observation(
        object_points=rng.normal(size=(n_object, 3)),
        background_points=rng.normal(size=(n_background, 3)),
        goal_flow=rng.normal(size=(n_object, 3)) * 0.1,
    )


def test_observation_is_float32_read_only_copy():
    source = np.zeros((5, 3))
    obs = Observation(object_points=source, background_points=np.zeros((2, 3)), goal_flow=np.zeros((5, 3)))
    assert obs.object_points.dtype == np.float32
    source[0, 0] = 1.0
    assert obs.object_points[0, 0] == 0.0
    with pytest.raises(ValueError):
        obs.object_points[0, 0] = 2.0
    assert obs.n_object == 5 and obs.n_background == 2


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(object_points=np.zeros((0, 3)), goal_flow=np.zeros((0, 3))), "no object points"),
        (dict(object_points=np.zeros((5, 2))), "object_points must have shape"),
        (dict(goal_flow=np.zeros((4, 3))), "goal_flow must match"),
        (dict(object_points=np.full((5, 3), np.nan)), "object_points contains NaN"),
        (dict(background_points=np.array([[0.0, np.inf, 0.0]])), "background_points contains NaN"),
        (dict(goal_flow=np.full((5, 3), np.nan)), "goal_flow contains NaN"),
    ],
)
def test_observation_rejects_bad_input(kwargs, message):
    base = dict(
        object_points=np.zeros((5, 3)), background_points=np.zeros((3, 3)), goal_flow=np.zeros((5, 3))
    )
    base.update(kwargs)
    with pytest.raises(ValueError, match=message):
        Observation(**base)


def test_observation_dict_round_trip_and_key_errors():
    obs = _obs()
    again = Observation.from_dict(obs.to_dict())
    np.testing.assert_array_equal(again.goal_flow, obs.goal_flow)
    with pytest.raises(KeyError, match="lacks keys"):
        Observation.from_dict({"object_points": obs.object_points})
    with pytest.raises(KeyError, match="unknown keys"):
        Observation.from_dict({**obs.to_dict(), "rgb": np.zeros(3)})


def test_action_validation():
    Action(leg="FL", point_index=3, motion=[1.0, -1.0, 0.0])
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        Action(leg="FL", point_index=3, motion=[1.5, 0.0, 0.0])
    with pytest.raises(ValueError, match="NaN"):
        Action(leg="FL", point_index=3, motion=[np.nan, 0.0, 0.0])
    with pytest.raises(ValueError, match="shape"):
        Action(leg="FL", point_index=3, motion=[0.0, 0.0])
    with pytest.raises(ValueError, match=">= 0"):
        Action(leg="FL", point_index=-1, motion=[0.0, 0.0, 0.0])
    with pytest.raises(TypeError):
        Action(leg="FL", point_index=1.5, motion=[0.0, 0.0, 0.0])


def test_encode_decode_round_trip_two_legs():
    legs = ("FL", "FR")
    space = action_space(legs, n_object=400)
    action = Action(leg="FR", point_index=399, motion=[0.25, -0.5, 1.0])
    vector = encode_action(action, legs, 400)
    assert space.contains(vector)
    decoded = decode_action(vector, legs, 400)
    assert decoded.leg == "FR" and decoded.point_index == 399
    np.testing.assert_allclose(decoded.motion, action.motion)


def test_decode_rejects_bad_vectors():
    legs = ("FL",)
    with pytest.raises(ValueError, match="shape"):
        decode_action(np.zeros(4), legs)
    with pytest.raises(ValueError, match="NaN"):
        decode_action(np.array([0, 0, np.nan, 0, 0]), legs)
    with pytest.raises(ValueError, match="integral"):
        decode_action(np.array([1.5, 0, 0, 0, 0]), legs)
    with pytest.raises(IndexError, match="leg index"):
        decode_action(np.array([1, 1, 0, 0, 0]), legs)
    with pytest.raises(IndexError, match="out of range"):
        decode_action(np.array([400, 0, 0, 0, 0]), legs, n_object=400)
    with pytest.raises(ValueError, match="unknown leg"):
        encode_action(Action(leg="RR", point_index=0, motion=np.zeros(3)), legs)


def test_spaces_shapes_and_env_conformance():
    space = observation_space(400, 400)
    assert space["object_points"].shape == (400, 3)
    assert space["background_points"].shape == (400, 3)
    assert space["goal_flow"].shape == (400, 3)
    env = PushBoxEnv(seed=1)
    obs, _ = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    assert action_space(("FL",)).shape == (5,)
    with pytest.raises(ValueError, match="distinct"):
        action_space(("FL", "FL"))


def test_batch_validation():
    batch = {k: v[None] for k, v in _obs().to_dict().items()}
    validate_observation_batch(batch, 5, 4)
    with pytest.raises(ValueError, match=r"\(B, 6, 3\)"):
        validate_observation_batch(batch, 6, 4)
    batch["goal_flow"] = batch["goal_flow"].copy()
    batch["goal_flow"][0, 0, 0] = np.nan
    with pytest.raises(ValueError, match="goal_flow contains NaN"):
        validate_observation_batch(batch, 5, 4)
