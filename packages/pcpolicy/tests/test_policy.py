import dataclasses

import numpy as np
import pytest
import torch

import pcpolicy
from pcpolicy import (
    Action,
    FlowPolicy,
    HybridTD3,
    Observation,
    PlanningPolicy,
    Policy,
    RandomLocationPolicy,
    default_config,
)
from pcpolicy.testing import PushBoxEnv, make_push_vec_env, tiny_env_config


def _observations(config=None, n=4, seed=0):
    env = PushBoxEnv(config or tiny_env_config(), seed=seed)
    return [Observation.from_dict(env.reset(seed=seed + i)[0]) for i in range(n)]


def _tiny_policy(legs=("FL",), seed=0):
    env_config = tiny_env_config()
    config = default_config(legs=legs, n_object=env_config.n_object, n_background=env_config.n_background)
    return Policy.create(config, seed=seed)


def test_maps_shapes_for_one_and_two_legs():
    obs = _observations()[0]
    for legs in (("FL",), ("FL", "FR")):
        policy = _tiny_policy(legs)
        assert policy.critic_map(obs).shape == (32, len(legs))
        motion = policy.actor_map(obs)
        assert motion.shape == (32, len(legs), 3) and np.all(np.abs(motion) <= 1)
        action = policy.act(obs)
        assert action.leg in legs and 0 <= action.point_index < 32
        q = policy.critic_map(obs)
        assert q[action.point_index, legs.index(action.leg)] == pytest.approx(q.max())



def test_actor_map_alone_gives_the_motions_of_maps():
    """actor_map runs the actor alone; its motions are maps()'s, for a learned and a flow-trained policy."""
    obs = _observations()[0]
    env_config = tiny_env_config()
    flow = Policy.create(default_config(legs=("FL", "FR"), n_object=env_config.n_object,
                                        n_background=env_config.n_background, motion_policy="flow"), seed=0)
    for policy in (_tiny_policy(("FL", "FR")), flow):
        np.testing.assert_allclose(policy.actor_map(obs), policy.maps(obs)[1], rtol=1e-6, atol=1e-7)

def test_policy_accepts_any_cloud_size_and_rejects_bad_input():
    policy = _tiny_policy()
    obs = _observations(dataclasses.replace(tiny_env_config(), n_object=50, n_background=10))[0]
    assert policy.critic_map(obs).shape == (50, 1)
    with pytest.raises(ValueError, match="NaN"):
        policy.act({**obs.to_dict(), "goal_flow": np.full((50, 3), np.nan)})
    with pytest.raises(TypeError):
        policy.act(np.zeros((50, 3)))


def test_checkpoint_round_trip_gives_identical_actions(tmp_path):
    policy = _tiny_policy(("FL", "FR"), seed=3)
    path = policy.save(tmp_path / "policy.pt")
    loaded = Policy.from_checkpoint(path)
    assert loaded.legs == ("FL", "FR")
    assert loaded.config == policy.config
    assert loaded.checkpoint_version == pcpolicy.__version__
    for obs in _observations(n=5):
        a, b = policy.act(obs), loaded.act(obs)
        assert (a.leg, a.point_index) == (b.leg, b.point_index)
        np.testing.assert_array_equal(a.motion, b.motion)
        np.testing.assert_array_equal(policy.critic_map(obs), loaded.critic_map(obs))
    raw = torch.load(path, weights_only=True)
    assert raw["format"] == "pcpolicy.Policy" and raw["pcpolicy_version"] == pcpolicy.__version__
    assert raw["config"]["network"]["name"] == "cpu"


def test_checkpoint_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        Policy.from_checkpoint(tmp_path / "missing.pt")
    torch.save({"something": 1}, tmp_path / "other.pt")
    with pytest.raises(ValueError, match="not a pcpolicy"):
        Policy.from_checkpoint(tmp_path / "other.pt")


def test_training_resumes_with_model_optimiser_buffer_and_counters(tmp_path):
    env_config = tiny_env_config()
    config = default_config(n_object=32, n_background=32, learning_starts=10, buffer_size=200, batch_size=8)
    model = HybridTD3("PointCloudPolicy", make_push_vec_env(2, env_config, seed=0), config, seed=0)
    model.learn(20)
    model.save_training_state(tmp_path / "run")
    resumed = HybridTD3.load_training_state(tmp_path / "run", make_push_vec_env(2, env_config, seed=1))
    assert resumed.num_timesteps == model.num_timesteps == 20
    assert resumed._n_updates == model._n_updates > 0
    assert resumed._n_actor_updates == model._n_actor_updates
    assert resumed.replay_buffer.pos == model.replay_buffer.pos
    for name in model.replay_buffer.index_shapes:
        np.testing.assert_array_equal(resumed.replay_buffer.indices[name], model.replay_buffer.indices[name])
    for a, b in zip(model.critic.parameters(), resumed.critic.parameters(), strict=False):
        assert torch.equal(a, b)
    saved_state = model.critic.optimizer.state_dict()["state"]
    resumed_state = resumed.critic.optimizer.state_dict()["state"]
    assert saved_state.keys() == resumed_state.keys()
    assert all(torch.equal(saved_state[k]["exp_avg"], resumed_state[k]["exp_avg"]) for k in saved_state)
    obs = _observations(n=1)[0]
    assert (
        Policy.from_checkpoint(tmp_path / "run" / "policy.pt").act(obs).point_index
        == model.to_policy().act(obs).point_index
    )
    resumed.learn(10, reset_num_timesteps=False)
    assert resumed.num_timesteps == 30 and resumed._n_updates > model._n_updates


def test_random_location_baseline_uses_actor_motion():
    policy = _tiny_policy()
    baseline = RandomLocationPolicy(policy, seed=0)
    obs = _observations(n=1)[0]
    actions = [baseline.act(obs) for _ in range(40)]
    assert len({a.point_index for a in actions}) > 10
    motion = policy.actor_map(obs)
    for a in actions[:5]:
        np.testing.assert_allclose(a.motion, motion[a.point_index, 0], atol=1e-6)


def test_flow_baseline_moves_along_flow():
    policy = _tiny_policy()
    baseline = FlowPolicy(policy, motion_scale=0.12)
    obs = _observations(n=1)[0]
    action = baseline.act(obs)
    expected = np.clip(obs.goal_flow[action.point_index] / 0.12, -1, 1)
    np.testing.assert_allclose(action.motion, expected, atol=1e-6)
    with pytest.raises(ValueError):
        FlowPolicy(policy, motion_scale=0.0)


def test_planning_baseline_pushes_centre_of_trailing_side():
    config = dataclasses.replace(tiny_env_config(), n_object=400, yaw_range_deg=(0.0, 0.0))
    env = PushBoxEnv(config, seed=0)
    obs = Observation.from_dict(env.reset(seed=0)[0])
    centre, _ = env.box_pose
    action = PlanningPolicy(("FL", "FR"), motion_scale=0.12).act(obs)
    point = obs.object_points[action.point_index]
    length, width, height = env.box_size
    assert point[0] == pytest.approx(centre[0] - length / 2, abs=0.01)  # the side facing away from the goal
    assert abs(point[1] - centre[1]) < 0.015 and abs(point[2] - (config.ground_z + height / 2)) < 0.015
    assert action.motion[0] > 0.5 and abs(action.motion[1]) < 0.05 and action.motion[2] < 0
    assert action.leg == ("FL" if point[1] >= 0 else "FR")
    # The scripted push solves the simple task: pushing there moves the box toward the goal.
    before = env.mean_flow()
    env.step(pcpolicy.encode_action(action, config.legs, config.n_object))
    assert env.mean_flow() < before / 2


def test_planning_baseline_pushes_low_at_a_set_contact_height():
    """contact_height puts the push contact that far above the lowest point, still on the trailing side's centre
    line; bad heights are named."""
    config = dataclasses.replace(tiny_env_config(), n_object=400, yaw_range_deg=(0.0, 0.0))
    env = PushBoxEnv(config, seed=0)
    obs = Observation.from_dict(env.reset(seed=0)[0])
    centre, _ = env.box_pose
    length, _, _ = env.box_size
    lowest = obs.object_points[:, 2].min()
    action = PlanningPolicy(("FL", "FR"), motion_scale=0.12, contact_height=0.01, push_down=0.0).act(obs)
    point = obs.object_points[action.point_index]
    assert point[2] - lowest == pytest.approx(0.01, abs=0.008)
    assert point[0] == pytest.approx(centre[0] - length / 2, abs=0.01) and abs(point[1] - centre[1]) < 0.015
    assert action.motion[0] > 0.5 and action.motion[2] == 0.0
    for bad in (-0.01, float("nan")):
        with pytest.raises(ValueError, match="contact_height"):
            PlanningPolicy(("FL",), contact_height=bad)


def _visible_cube_flip(half: float, seed: int, pivot, rotation, shift=(0.0, 0.0, 0.0)):
    """A cube's top, robot-facing and left faces (600 points) whose goal turns it by `rotation` about `pivot`
    and then moves it by `shift`; returns (points, observation)."""
    rng = np.random.default_rng(seed)
    points = rng.uniform(-half, half, size=(600, 3))
    face = rng.integers(0, 3, size=600)
    points[face == 0, 2] = half  # top
    points[face == 1, 0] = -half  # face toward the robot
    points[face == 2, 1] = half  # left side
    pivot = np.asarray(pivot)
    goal = (points - pivot) @ np.asarray(rotation).T + pivot + np.asarray(shift)
    return points, Observation(object_points=points, background_points=np.zeros((0, 3)), goal_flow=goal - points)


def test_planning_baseline_flips_at_top_edge():
    # A 10 cm cube whose goal is a +90 deg pitch about its front-bottom edge (top goes forward, +x).
    points, obs = _visible_cube_flip(0.05, 0, pivot=[0.05, 0.0, -0.05],
                                     rotation=[[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # +90° about y
    policy = PlanningPolicy(("FL",))
    assert policy.is_flip(obs)
    action = policy.act(obs)
    point = points[action.point_index]
    assert point[2] == pytest.approx(0.05) and point[0] < -0.04 and abs(point[1]) < 0.02
    assert action.motion[0] > 0.9


def test_planning_flip_lift_tilts_the_flip_motion_up_and_keeps_its_direction():
    points, obs = _visible_cube_flip(0.05, 0, pivot=[0.05, 0.0, -0.05],
                                     rotation=[[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    flat, lifted = PlanningPolicy(("FL",)).act(obs), PlanningPolicy(("FL",), flip_lift=0.6).act(obs)
    assert lifted.point_index == flat.point_index
    np.testing.assert_allclose(lifted.motion, [0.8 * flat.motion[0], 0.8 * flat.motion[1], 0.6], atol=1e-9)
    for bad in (1.0, -0.1, float("nan")):
        with pytest.raises(ValueError, match="flip_lift"):
            PlanningPolicy(("FL",), flip_lift=bad)


def test_planning_flip_direction_ignores_the_goal_translation():
    # The box tips over its right bottom edge (+90 deg about x: the top goes to -y) and its goal is also 15 cm
    # ahead, as in box-flip-push: the push must be sideways, from the top's left edge, not forward.
    points, obs = _visible_cube_flip(0.04, 1, pivot=[0.0, -0.04, -0.04],
                                     rotation=[[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]],
                                     shift=[0.15, 0.0, 0.0])
    policy = PlanningPolicy(("FL", "FR"))
    assert policy.is_flip(obs)
    action = policy.act(obs)
    point = points[action.point_index]
    assert action.motion[1] < -0.9 and abs(action.motion[0]) < 0.1
    assert point[2] == pytest.approx(0.04) and point[1] > 0.03


def test_action_decodes_in_env():
    env = PushBoxEnv(tiny_env_config(), seed=0)
    obs, _ = env.reset(seed=0)
    action = Action(leg="FL", point_index=3, motion=[0.5, 0.0, -0.2])
    _, reward, terminated, truncated, info = env.step(pcpolicy.encode_action(action, ("FL",), 32))
    assert reward == pytest.approx(-info["mean_flow"]) and isinstance(terminated, bool)
    with pytest.raises(IndexError):
        env.step(np.array([40, 0, 0, 0, 0], dtype=np.float32))


def test_shipped_checkpoint_solves_the_selftest_task():
    from pcpolicy import shipped_checkpoint
    from pcpolicy.testing import evaluate, selftest_env_config

    policy = Policy.from_checkpoint(shipped_checkpoint())
    assert policy.legs == ("FL",) and policy.config.n_object == 64
    learned = evaluate(policy, selftest_env_config(64, 64), episodes=30, seed=7_000)
    random_location = evaluate(
        RandomLocationPolicy(policy, seed=0), selftest_env_config(64, 64), episodes=30, seed=7_000
    )
    assert learned.success_rate >= 0.7
    assert learned.success_rate >= random_location.success_rate + 0.2
    with pytest.raises(ValueError, match="unknown shipped checkpoint"):
        shipped_checkpoint("nope")


def _turned(points: np.ndarray, axis, angle_rad: float, shift) -> np.ndarray:
    """points rotated by angle_rad about axis through their centroid, then shifted."""
    axis = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    skew = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    turn = np.eye(3) + np.sin(angle_rad) * skew + (1 - np.cos(angle_rad)) * skew @ skew
    centre = points.mean(axis=0)
    return (points - centre) @ turn.T + centre + np.asarray(shift)


@pytest.mark.parametrize("axis, angle_deg, tilt_deg", [
    ((1, 0, 0), 90.0, 90.0),  # a flip to the side
    ((0, 1, 0), -45.0, 45.0),  # half a flip forward
    ((0, 0, 1), 70.0, 0.0),  # a turn about the vertical asks for no tilt
    ((1, 1, 0), 30.0, 30.0),
])
def test_goal_tilt_is_the_angle_the_goal_turns_the_vertical_by(axis, angle_deg, tilt_deg):
    rng = np.random.default_rng(3)
    points = rng.uniform([0.26, -0.04, -0.28], [0.34, 0.04, -0.22], size=(64, 3))
    goal = _turned(points, axis, np.radians(angle_deg), [0.15, -0.03, 0.0])
    assert pcpolicy.goal_tilt_deg(points, goal - points) == pytest.approx(tilt_deg, abs=1e-6)


def test_batched_goal_tilt_is_goal_tilt_cloud_by_cloud_in_float32():
    rng = np.random.default_rng(1)
    clouds, flows = [], []
    for k in range(6):
        points = rng.uniform(-0.04, 0.04, size=(64, 3)) + np.array([0.3, 0.0, -0.25])
        axis = [(1.0, 0.0, 0.0), (0.0, 0.0, 1.0), rng.normal(size=3)][k % 3]
        clouds.append(points)
        flows.append(_turned(points, axis, rng.uniform(0.0, np.pi), rng.uniform(-0.1, 0.1, size=3)) - points)
    expected = [pcpolicy.goal_tilt_deg(p, f) for p, f in zip(clouds, flows, strict=True)]
    tilt = pcpolicy.goal_tilt_deg_batch(torch.as_tensor(np.array(clouds), dtype=torch.float32),
                                        torch.as_tensor(np.array(flows), dtype=torch.float32))
    assert tilt.dtype == torch.float32 and tilt.shape == (6,)
    np.testing.assert_allclose(tilt.numpy(), expected, atol=0.05)
    assert min(expected) < 30.0 < max(expected)


@pytest.mark.parametrize("points, flow, match", [
    (np.zeros((2, 3)), np.zeros((2, 3)), "N >= 3"),
    (np.zeros((8, 3)), np.zeros((8, 2)), "same shape"),
    (np.full((8, 3), np.nan), np.zeros((8, 3)), "non-finite"),
])
def test_goal_tilt_names_bad_input(points, flow, match):
    with pytest.raises(ValueError, match=match):
        pcpolicy.goal_tilt_deg(points, flow)


def test_greedy_action_takes_the_best_allowed_pair_and_names_bad_maps():
    scores = np.array([[0.1, -np.inf], [0.7, 0.7], [-np.inf, 0.2]])
    motions = np.arange(18, dtype=np.float32).reshape(3, 2, 3) / 18.0
    action = pcpolicy.greedy_action(scores, motions, ("FL", "FR"))
    assert (action.point_index, action.leg) == (1, "FL")  # a tie goes to the first pair
    np.testing.assert_array_equal(action.motion, motions[1, 0])
    with pytest.raises(ValueError, match="no \\(point, leg\\) pair has a finite score"):
        pcpolicy.greedy_action(np.full((3, 2), -np.inf), motions, ("FL", "FR"))
    with pytest.raises(ValueError, match="NaN"):
        pcpolicy.greedy_action(np.where(scores == 0.2, np.nan, scores), motions, ("FL", "FR"))
    with pytest.raises(ValueError, match="needs scores"):
        pcpolicy.greedy_action(scores, motions, ("FL",))
