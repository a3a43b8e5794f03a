import numpy as np
import pytest

from legctl import GaitConfig, GaitSchedule, ImpedanceGains, bezier_swing, impedance_torques, raibert_foothold
from legctl.impedance import clip_torques, joint_limit_torques


def test_trot_schedule_pairs_diagonals():
    gait = GaitSchedule(GaitConfig(period=0.4, duty=0.5), start_time=1.0)
    first = gait.contact(1.05)
    second = gait.contact(1.25)
    assert first.tolist() == [True, False, False, True]
    assert second.tolist() == [False, True, True, False]
    horizon = gait.horizon(1.0, 16, 0.025)
    assert horizon[:8].tolist() == [[True, False, False, True]] * 8
    assert horizon[8:].tolist() == [[False, True, True, False]] * 8
    assert gait.stance_duration == pytest.approx(0.2) and gait.swing_duration == pytest.approx(0.2)
    progress = gait.swing_progress(1.3)
    assert progress[0] == pytest.approx(0.5) and progress[1] == 0.0  # FL mid-swing, FR in stance


def test_bezier_swing_endpoints_apex_and_velocity():
    start, end = np.array([0.0, 0.0, 0.02]), np.array([0.1, 0.05, 0.02])
    p0, v0 = bezier_swing(start, end, 0.06, 0.0, 0.2)
    p1, v1 = bezier_swing(start, end, 0.06, 1.0, 0.2)
    mid, _ = bezier_swing(start, end, 0.06, 0.5, 0.2)
    np.testing.assert_allclose(p0, start)
    np.testing.assert_allclose(p1, end)
    np.testing.assert_allclose(v0, 0.0, atol=1e-12)
    np.testing.assert_allclose(v1, 0.0, atol=1e-12)
    assert mid[2] == pytest.approx(0.08)
    heights = [bezier_swing(start, end, 0.06, s, 0.2)[0][2] for s in np.linspace(0, 1, 41)]
    assert max(heights) == pytest.approx(0.08, abs=1e-3)
    # velocity is the time derivative of position
    s, h = 0.3, 1e-6
    pa, va = bezier_swing(start, end, 0.06, s, 0.2)
    pb, _ = bezier_swing(start, end, 0.06, s + h, 0.2)
    np.testing.assert_allclose((pb - pa) / (h * 0.2), va, rtol=1e-4, atol=1e-6)


def test_raibert_foothold_leads_with_velocity():
    hip = np.array([0.19, 0.13, 0.28])
    still = raibert_foothold(hip, np.zeros(3), np.zeros(3), np.zeros(3), 0.0, 0.2, 0.1, ground_height=0.02)
    np.testing.assert_allclose(still, [0.19, 0.13, 0.02])
    moving = raibert_foothold(hip, np.zeros(3), np.array([0.3, 0, 0]), np.array([0.3, 0, 0]), 0.0, 0.2, 0.1)
    assert moving[0] == pytest.approx(0.19 + 0.3 * 0.1 + 0.3 * 0.1)
    # slower than commanded: step less far
    slow = raibert_foothold(hip, np.zeros(3), np.array([0.1, 0, 0]), np.array([0.3, 0, 0]), 0.0, 0.2, 0.1)
    assert slow[0] < moving[0]
    turning = raibert_foothold(hip, np.zeros(3), np.zeros(3), np.zeros(3), 1.0, 0.2, 0.1)
    assert turning[1] > hip[1] - 1e-12 and turning[0] < hip[0]  # a front-left hip moves left/back on +yaw


def test_impedance_torque_is_jacobian_transpose_force():
    rng = np.random.default_rng(0)
    jac = rng.normal(size=(3, 3))
    gains = ImpedanceGains()
    p, v = rng.normal(size=3), rng.normal(size=3)
    p_des, v_des = rng.normal(size=3), rng.normal(size=3)
    gravity = rng.normal(size=3)
    tau = impedance_torques(jac, p, v, p_des, v_des, gains, gravity)
    force = 450.0 * (p_des - p) + 10.0 * (v_des - v)
    np.testing.assert_allclose(tau, jac.T @ force + gravity)
    assert gains.kp == (450.0, 450.0, 450.0) and gains.kd == (10.0, 10.0, 10.0)
    with pytest.raises(ValueError):
        ImpedanceGains(kp=(1.0, 2.0))


def test_joint_limits_and_torque_clipping():
    lower, upper = np.array([-1.0, 0.0]), np.array([1.0, 2.0])
    tau = joint_limit_torques(np.array([-0.98, 1.0]), np.zeros(2), lower, upper)
    assert tau[0] > 0 and tau[1] == 0.0
    tau = joint_limit_torques(np.array([0.0, 1.99]), np.zeros(2), lower, upper)
    assert tau[1] < 0 and tau[0] == 0.0
    np.testing.assert_allclose(clip_torques(np.array([30.0, -50.0]), np.array([23.7, 35.55])), [23.7, -35.55])
    with pytest.raises(FloatingPointError, match="non-finite"):
        clip_torques(np.array([np.nan, 0.0]), np.array([1.0, 1.0]))


def _reference_whole_body(kin, rot, stance, forces_w, body_vel_w, stance_kd, des_w, vel_des_w, base_pos, lin_vel,
                          omega_w, kp, kd, max_force, q, dq, lower, upper, limits):
    """The per-leg formulas of whole_body_torques written out with numpy."""
    tau = np.zeros(12)
    free = np.zeros((4, 3))
    for leg in range(4):
        sl = slice(3 * leg, 3 * leg + 3)
        if stance[leg]:
            force = -(rot.T @ forces_w[leg]) + stance_kd * (-(rot.T @ body_vel_w) - kin.foot_vel[leg])
        else:
            r = des_w[leg] - base_pos
            p_b = rot.T @ r
            v_b = rot.T @ (vel_des_w[leg] - lin_vel - np.cross(omega_w, r))
            force = kp * (p_b - kin.foot_pos[leg]) + kd * (v_b - kin.foot_vel[leg])
            if np.linalg.norm(force) > max_force:
                force = force * max_force / np.linalg.norm(force)
            free[leg] = force
        tau[sl] = kin.jacobians[leg].T @ force + kin.gravity_torques[sl]
    tau += joint_limit_torques(q, dq, lower, upper)
    return clip_torques(tau, limits), free


def test_whole_body_torques_match_the_leg_formulas(model):
    from legctl.impedance import whole_body_torques
    from legctl.state import rpy_to_matrix

    rng = np.random.default_rng(0)
    for trial in range(20):
        q = rng.uniform(model.joint_lower, model.joint_upper)
        q[0] = model.joint_lower[0] + 0.01  # inside the end-stop band
        dq = rng.normal(size=12)
        kin = model.kinematics(q, dq)
        rot = rpy_to_matrix(rng.normal(scale=0.2, size=3))
        stance = rng.random(4) < 0.5
        args = (rot, stance, rng.normal(scale=30, size=(4, 3)), rng.normal(size=3), np.array([5.0, 5.0, 2.0]),
                rng.normal(scale=0.3, size=(4, 3)), rng.normal(size=(4, 3)), rng.normal(scale=0.1, size=3),
                rng.normal(size=3), rng.normal(size=3), np.full(3, 450.0), np.full(3, 10.0),
                40.0 if trial % 2 else np.inf, q, dq, model.joint_lower, model.joint_upper, model.torque_limits)
        tau, free = whole_body_torques(kin.jacobians, kin.foot_pos, kin.foot_vel, kin.gravity_torques, *args)
        tau_ref, free_ref = _reference_whole_body(kin, *args)
        np.testing.assert_allclose(tau, tau_ref, atol=1e-9)
        np.testing.assert_allclose(free, free_ref, atol=1e-9)
        assert np.all(np.abs(tau) <= model.torque_limits + 1e-12)


def test_whole_body_torques_refuse_non_finite_results(model):
    from legctl.impedance import whole_body_torques

    q = np.tile([0.0, 0.9, -1.8], 4)
    kin = model.kinematics(q)
    zeros = np.zeros((4, 3))
    bad_forces = zeros.copy()
    bad_forces[0, 0] = np.nan
    with pytest.raises(FloatingPointError, match="non-finite"):
        whole_body_torques(kin.jacobians, kin.foot_pos, kin.foot_vel, kin.gravity_torques, np.eye(3),
                           np.ones(4, dtype=bool), bad_forces, np.zeros(3), np.ones(3), zeros, zeros, np.zeros(3),
                           np.zeros(3), np.zeros(3), np.ones(3), np.ones(3), np.inf, q, np.zeros(12),
                           model.joint_lower, model.joint_upper, model.torque_limits)


def test_scalar_gait_helpers_match_array_versions():
    gait = GaitSchedule(GaitConfig(period=0.4, duty=0.5, offsets=(0.0, 0.5, 0.25, 0.75)), start_time=0.37)
    for t in np.linspace(0.37, 2.0, 97):
        contact, progress = gait.contact_and_swing_progress(t)
        assert contact.tolist() == gait.contact(t).tolist()
        np.testing.assert_allclose(progress, gait.swing_progress(t), atol=1e-12)
