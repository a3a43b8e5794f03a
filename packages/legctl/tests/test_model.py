import numpy as np
import pytest

from legctl import RobotState, UnreachableError
from legctl.state import matrix_to_quat, quat_to_matrix, rpy_to_matrix


def test_model_loads_limits_and_mass(model):
    assert 11.0 < model.mass < 14.0
    assert model.joint_names[0] == "FL_hip_joint" and model.joint_names[-1] == "RR_calf_joint"
    np.testing.assert_allclose(model.torque_limits[:3], [23.7, 23.7, 35.55])
    assert np.all(model.joint_lower < model.joint_upper)


def test_standing_feet_under_hips(model, stand_q):
    feet = model.foot_positions_base(stand_q)
    assert np.allclose(feet[:, 2], feet[0, 2]) and -0.29 < feet[0, 2] < -0.24
    assert np.allclose(np.abs(feet[:, 0]), 0.1881, atol=0.02)
    # left legs on the left
    assert feet[0, 1] > 0 and feet[1, 1] < 0


def test_jacobians_match_finite_differences(model, stand_q):
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = stand_q + rng.uniform(-0.3, 0.3, 12)
        kin = model.kinematics(q)
        eps = 1e-6
        for j in range(12):
            dq = np.zeros(12)
            dq[j] = eps
            diff = (model.foot_positions_base(q + dq) - model.foot_positions_base(q - dq)) / (2 * eps)
            leg, col = divmod(j, 3)
            np.testing.assert_allclose(diff[leg], kin.jacobians[leg][:, col], atol=1e-6)
            others = [i for i in range(4) if i != leg]
            assert np.allclose(diff[others], 0.0, atol=1e-9)


def test_world_jacobian_is_rotated_base_jacobian(model, stand_q):
    quat = matrix_to_quat(rpy_to_matrix([0.1, -0.2, 0.7]))
    jw = model.foot_jacobians_world(quat, stand_q)
    jb = model.foot_jacobians_base(stand_q)
    np.testing.assert_allclose(jw, quat_to_matrix(quat) @ jb, atol=1e-12)
    base = np.array([0.3, -0.1, 0.28])
    feet_w = model.foot_positions_world(base, quat, stand_q)
    np.testing.assert_allclose(feet_w, model.foot_positions_base(stand_q) @ quat_to_matrix(quat).T + base)


def test_foot_velocity_world_matches_finite_difference(model, stand_q):
    rng = np.random.default_rng(1)
    q = stand_q + rng.uniform(-0.2, 0.2, 12)
    dq = rng.normal(size=12)
    v = np.array([0.2, -0.1, 0.05])
    omega_b = np.array([0.3, -0.2, 0.5])
    quat = matrix_to_quat(rpy_to_matrix([0.05, 0.1, 0.3]))
    state = RobotState(time=0.0, base_pos=np.zeros(3), base_quat=quat, base_lin_vel=v, base_ang_vel=omega_b,
                       q=q, dq=dq, foot_contact=np.ones(4, bool))
    h = 1e-6
    rot = quat_to_matrix(quat)
    omega_w = rot @ omega_b
    angle = np.linalg.norm(omega_w) * h
    axis = omega_w / np.linalg.norm(omega_w)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rot2 = (np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k) @ rot
    p1 = model.foot_positions_world(np.zeros(3), quat, q)
    p2 = model.foot_positions_world(v * h, matrix_to_quat(rot2), q + dq * h)
    np.testing.assert_allclose((p2 - p1) / h, model.foot_velocities_world(state), atol=1e-4)


@pytest.mark.parametrize("leg", ["FL", "FR", "RL", "RR"])
def test_ik_round_trip(model, leg, stand_q):
    rng = np.random.default_rng(2)
    sl = model.leg_joints(leg)
    for _ in range(5):
        q = stand_q.copy()
        q[sl] = rng.uniform(model.joint_lower[sl] * 0.5 + model.joint_upper[sl] * 0.5 - 0.4,
                            model.joint_lower[sl] * 0.5 + model.joint_upper[sl] * 0.5 + 0.4)
        q[sl] = np.clip(q[sl], model.joint_lower[sl], model.joint_upper[sl])
        target = model.foot_positions_base(q)[model.leg_index(leg)]
        res = model.inverse_kinematics(leg, target)
        assert res.success, res
        assert res.error < 1e-4
        q2 = stand_q.copy()
        q2[sl] = res.q_leg
        np.testing.assert_allclose(model.foot_positions_base(q2)[model.leg_index(leg)], target, atol=1e-4)
        assert np.all(res.q_leg >= model.joint_lower[sl] - 1e-12) and np.all(res.q_leg <= model.joint_upper[sl])


def test_reachability(model):
    hip = model.hip_positions[0]
    assert model.is_reachable("FL", hip + [0.05, 0.08, -0.2])
    assert not model.is_reachable("FL", hip + [0.6, 0.0, 0.0])  # beyond leg length
    res = model.inverse_kinematics("FL", hip + [0.6, 0.0, 0.0])
    assert not res.success and res.error > 0.1
    with pytest.raises(ValueError, match="unknown leg"):
        model.inverse_kinematics("XX", hip)
    with pytest.raises(ValueError, match="finite"):
        model.inverse_kinematics("FL", np.array([np.nan, 0, 0]))


@pytest.mark.parametrize("leg", ["FL", "FR"])
def test_com_shift_pose(model, leg, stand_q):
    base = np.array([0.1, -0.2, 0.28])
    quat = matrix_to_quat(rpy_to_matrix([0.0, 0.0, 0.4]))
    feet_before = model.foot_positions_world(base, quat, stand_q)
    pose = model.com_shift_pose(leg, base, quat, stand_q, margin=0.04)
    li = model.leg_index(leg)
    support = [i for i in range(4) if i != li]
    feet_after = model.foot_positions_world(pose.base_pos, pose.base_quat, pose.q)
    np.testing.assert_allclose(feet_after[support], feet_before[support], atol=2e-3)
    assert pose.support_margin >= 0.04 - 5e-3
    rot = quat_to_matrix(pose.base_quat)
    assert abs(rot[2, 2] - 1.0) < 1e-4  # trunk level
    assert abs(np.arctan2(rot[1, 0], rot[0, 0]) - 0.4) < 1e-3
    assert abs(pose.base_pos[2] - 0.28) < 0.01
    assert np.all(pose.q >= model.joint_lower - 1e-9) and np.all(pose.q <= model.joint_upper + 1e-9)
    # the CoM moved away from the lifted leg
    com_before = feet_before.mean(axis=0)
    toward_lifted = feet_before[li, :2] - com_before[:2]
    assert (pose.com[:2] - base[:2]) @ toward_lifted < 0


def test_com_shift_infeasible_margin_raises(model, stand_q):
    with pytest.raises(UnreachableError, match="COM shift"):
        model.com_shift_pose("FL", np.array([0, 0, 0.28]), np.array([1.0, 0, 0, 0]), stand_q, margin=0.2)


def test_robot_state_validation(stand_q):
    good = dict(time=0.0, base_pos=np.zeros(3), base_quat=np.array([1.0, 0, 0, 0]), base_lin_vel=np.zeros(3),
                base_ang_vel=np.zeros(3), q=stand_q, dq=np.zeros(12), foot_contact=np.ones(4, bool))
    RobotState(**good)
    with pytest.raises(ValueError, match="q must have shape"):
        RobotState(**{**good, "q": np.zeros(11)})
    with pytest.raises(ValueError, match="non-finite"):
        RobotState(**{**good, "base_pos": np.array([np.nan, 0, 0])})


def test_compiled_chain_kinematics_match_pinocchio(model):
    # The compiled leg chains are the default path; pinocchio's algorithms are the reference.
    assert model.uses_chain_kinematics
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = rng.uniform(model.joint_lower, model.joint_upper)
        dq = rng.normal(scale=3.0, size=12)
        gravity = rng.normal(scale=5.0, size=3)
        fast = model.kinematics(q, dq, gravity_base=gravity)
        reference = model.kinematics_pinocchio(q, dq, gravity_base=gravity)
        for name in ("foot_pos", "foot_vel", "jacobians", "com", "gravity_torques"):
            np.testing.assert_allclose(getattr(fast, name), getattr(reference, name), atol=1e-12, err_msg=name)


def test_kinematics_arrays_are_fresh_and_inputs_checked(model, stand_q):
    first = model.kinematics(stand_q)
    second = model.kinematics(stand_q + 0.1)
    assert not np.shares_memory(first.foot_pos, second.foot_pos)
    assert not np.allclose(first.foot_pos, second.foot_pos)
    with pytest.raises(ValueError, match="finite"):
        model.kinematics(np.full(12, np.nan))
    with pytest.raises(ValueError, match="shape"):
        model.kinematics(np.zeros(11))
    np.testing.assert_allclose(model.kinematics(stand_q.tolist()).foot_pos, first.foot_pos)  # lists convert


def test_compiled_ik_matches_the_numpy_reference(model):
    """inverse_kinematics runs one compiled kernel; on reachable and unreachable targets from two seeds it must
    agree with the numpy Gauss-Newton it replaces (success, angles, foot, error)."""
    assert model.uses_chain_kinematics
    rng = np.random.default_rng(0)
    stand = np.tile([0.0, 0.9, -1.8], 4)
    outcomes = []
    for k in range(120):
        leg = model.leg_names[k % 4]
        li, sl = model.leg_index(leg), model.leg_joints(leg)
        # Around the standing foot, out to well beyond the leg's reach
        target = model.foot_positions_base(stand)[li] + rng.uniform(-0.25, 0.25, 3)
        q_init = None if k % 3 == 0 else stand + rng.normal(0.0, 0.3, 12)
        fast = model.inverse_kinematics(leg, target, q_init=q_init)
        seeds = [stand if q_init is None else q_init, stand]
        reference = model._inverse_kinematics_python(li, sl, target, seeds, 1e-4, 60)
        assert fast.success == reference.success
        # Same iterations; rounding differs in the last bits, which 60 steps against a joint limit can grow
        np.testing.assert_allclose(fast.q_leg, reference.q_leg, atol=1e-6)
        np.testing.assert_allclose(fast.foot_pos, reference.foot_pos, atol=1e-6)
        assert fast.error == pytest.approx(reference.error, abs=1e-6)
        assert np.all(fast.q_leg >= model.joint_lower[sl]) and np.all(fast.q_leg <= model.joint_upper[sl])
        outcomes.append(fast.success)
    assert 20 < sum(outcomes) < 100  # both kinds of target were tested
