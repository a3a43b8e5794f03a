import dataclasses

import numpy as np
import pytest

from legctl import GroundTruthEstimator, KalmanConfig, KalmanEstimator, RobotState
from legctl.estimation import make_estimator
from legctl.state import matrix_to_quat, rpy_to_matrix


def _state(t, base, quat, q, dq, vel, contact=None, acc_b=None):
    return RobotState(time=t, base_pos=base, base_quat=quat, base_lin_vel=vel, base_ang_vel=np.zeros(3), q=q,
                      dq=dq, foot_contact=np.ones(4, bool) if contact is None else contact,
                      imu_acc=acc_b, imu_gyro=np.zeros(3), imu_quat=quat)


def test_ground_truth_passes_through(model, stand_q):
    s = _state(0.0, np.array([1.0, 2.0, 0.3]), np.array([1.0, 0, 0, 0]), stand_q, np.zeros(12), np.zeros(3),
               acc_b=np.array([0, 0, 9.81]))
    assert GroundTruthEstimator().update(s) is s
    assert make_estimator("ground_truth", model).name == "ground_truth"
    with pytest.raises(ValueError, match="unknown estimator"):
        make_estimator("magic", model)


def test_kalman_tracks_a_translating_base_with_planted_feet(model, stand_q):
    """Feet fixed on the ground, trunk moving at constant velocity: the joint angles (by IK) and the IMU are
    consistent with that motion; the filter, started with zero velocity, must find position and velocity."""
    dt = 0.001
    kf = KalmanEstimator(model, KalmanConfig(dt=dt))
    yaw = 0.3
    quat = matrix_to_quat(rpy_to_matrix([0.0, 0.0, yaw]))
    rot = rpy_to_matrix([0.0, 0.0, yaw])
    base0 = np.array([0.2, -0.1, 0.28])
    feet_w = base0 + model.foot_positions_base(stand_q) @ rot.T
    velocity = np.array([0.2, -0.1, 0.0])
    q = stand_q.copy()
    acc_b = rot.T @ np.array([0.0, 0.0, 9.81])  # specific force at constant velocity
    estimates = []
    q_prev = q.copy()
    for i in range(300):
        t = i * dt
        base = base0 + velocity * t
        for leg, name in enumerate(model.leg_names):
            res = model.inverse_kinematics(name, rot.T @ (feet_w[leg] - base), q_init=q, max_iter=10, tol=1e-7)
            q[model.leg_joints(name)] = res.q_leg
        dq = (q - q_prev) / dt if i else np.zeros(12)
        q_prev = q.copy()
        # the filter gets the true state only for its first position (initialisation)
        truth = _state(t, base, quat, q.copy(), dq, velocity, acc_b=acc_b)
        est = kf.update(truth)
        estimates.append((est.base_pos.copy(), est.base_lin_vel.copy(), base))
    pos, vel, base = estimates[-1]
    np.testing.assert_allclose(vel, velocity, atol=0.02)
    np.testing.assert_allclose(pos, base, atol=0.005)


def test_kalman_ignores_swing_feet_and_reports_imu_orientation(model, stand_q):
    kf = KalmanEstimator(model)
    quat = matrix_to_quat(rpy_to_matrix([0.02, -0.03, 0.1]))
    rot = rpy_to_matrix([0.02, -0.03, 0.1])
    contact = np.array([False, True, True, True])
    s = _state(0.0, np.array([0.0, 0.0, 0.28]), quat, stand_q, np.zeros(12), np.zeros(3), contact=contact,
               acc_b=rot.T @ np.array([0, 0, 9.81]))
    for i in range(200):
        est = kf.update(dataclasses.replace(s, time=i * 0.001))
    np.testing.assert_allclose(est.base_quat, quat, atol=1e-12)
    np.testing.assert_allclose(est.base_lin_vel, 0.0, atol=0.01)
    assert abs(est.base_pos[2] - 0.28) < 0.02
