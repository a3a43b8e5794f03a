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
