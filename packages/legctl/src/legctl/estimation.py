"""State estimation: ground-truth pass-through and a linear Kalman filter from IMU + leg kinematics."""

from __future__ import annotations

import dataclasses

import numpy as np

from .model import RobotModel
from .state import RobotState, quat_to_matrix

__all__ = ["GroundTruthEstimator", "KalmanConfig", "KalmanEstimator", "make_estimator"]


class GroundTruthEstimator:
    """Passes the simulator's state through unchanged."""

    name = "ground_truth"

    def reset(self) -> None:
        """Nothing to reset."""

    def update(self, state: RobotState) -> RobotState:
        """The state itself."""
        return state


@dataclasses.dataclass(frozen=True, kw_only=True)
class KalmanConfig:
    """Noise levels of the linear Kalman filter (standard deviations)."""

    dt: float = 0.001
    accel_noise: float = 0.5  # m/s^2, process noise on velocity
    position_noise: float = 0.002  # m, process noise on base position per step
    foot_noise_stance: float = 0.001  # m per step, process noise of a planted foot
    foot_noise_swing: float = 1.0  # m per step: a swinging foot is free
    kinematic_noise: float = 0.002  # m, foot-relative-position measurement
    velocity_noise: float = 0.05  # m/s, stance-foot velocity measurement
    height_noise: float = 0.002  # m, stance-foot height measurement
    swing_measure_noise: float = 100.0  # inflates all measurements of a swinging foot
    foot_height: float = 0.02  # m, foot centre above the ground when in contact (foot radius)


class KalmanEstimator:
    """Linear KF over [base position (3), base velocity (3), foot positions (4x3)] in the world.

    Orientation and angular rate come from the IMU (imu_quat, imu_gyro); base acceleration from imu_acc
    (specific force, base frame) drives the prediction; leg kinematics measure foot-minus-base positions,
    stance feet are assumed fixed (zero velocity) and on the ground plane. Contact flags pick which feet count.
    """

    name = "kalman"

    def __init__(self, model: RobotModel, config: KalmanConfig | None = None):
        self.model = model
        self.config = config or KalmanConfig()
        self.reset()

    def reset(self) -> None:
        """Forget the estimate; the next update initialises from that state's base position."""
        self._x = None
        self._p = None

    def update(self, state: RobotState) -> RobotState:
        """Fuse one sensor reading; returns the state with base_pos, base_lin_vel, base_quat, base_ang_vel
        replaced by the estimate (joint readings and contacts unchanged)."""
        cfg = self.config
        rot = quat_to_matrix(state.imu_quat)
        omega_b = state.imu_gyro
        kin = self.model.kinematics(state.q, state.dq)
        feet_rel_w = kin.foot_pos @ rot.T
        if self._x is None:
            x = np.zeros(18)
            x[0:3] = state.base_pos
            x[6:18] = (state.base_pos + feet_rel_w).reshape(-1)
            self._x = x
            self._p = np.eye(18) * 1e-4
        dt = cfg.dt
        contact = np.asarray(state.foot_contact, dtype=bool)
        acc_w = rot @ state.imu_acc + np.array([0.0, 0.0, -9.81])
        f_mat = np.eye(18)
        f_mat[0:3, 3:6] = np.eye(3) * dt
        x = f_mat @ self._x
        x[0:3] += 0.5 * dt * dt * acc_w
        x[3:6] += dt * acc_w
        q_diag = np.concatenate([np.full(3, cfg.position_noise ** 2), np.full(3, (cfg.accel_noise * dt) ** 2),
                                 np.repeat(np.where(contact, cfg.foot_noise_stance, cfg.foot_noise_swing) ** 2, 3)])
        p = f_mat @ self._p @ f_mat.T + np.diag(q_diag)
        # Measurements: foot - base = R p_b (12); -v = R(J dq) + omega x R p_b (12, stance); foot z = h (4).
        h = np.zeros((28, 18))
        y = np.zeros(28)
        r = np.zeros(28)
        omega_w = rot @ omega_b
        rel_vel_w = kin.foot_vel @ rot.T + np.cross(omega_w[None, :], feet_rel_w)
        for leg in range(4):
            rows = slice(3 * leg, 3 * leg + 3)
            h[rows, 0:3] = -np.eye(3)
            h[rows, 6 + 3 * leg:9 + 3 * leg] = np.eye(3)
            y[rows] = feet_rel_w[leg]
            scale = 1.0 if contact[leg] else cfg.swing_measure_noise
            r[rows] = (cfg.kinematic_noise * (1.0 if contact[leg] else 1.0)) ** 2
            vrows = slice(12 + 3 * leg, 15 + 3 * leg)
            h[vrows, 3:6] = np.eye(3)
            y[vrows] = -rel_vel_w[leg]
            r[vrows] = (cfg.velocity_noise * scale) ** 2
            h[24 + leg, 8 + 3 * leg] = 1.0
            y[24 + leg] = cfg.foot_height
            r[24 + leg] = (cfg.height_noise * scale) ** 2
        s = h @ p @ h.T + np.diag(r)
        gain = np.linalg.solve(s, h @ p).T
        x = x + gain @ (y - h @ x)
        p = (np.eye(18) - gain @ h) @ p
        self._x, self._p = x, 0.5 * (p + p.T)
        return dataclasses.replace(state, base_pos=x[0:3].copy(), base_lin_vel=x[3:6].copy(),
                                   base_quat=np.asarray(state.imu_quat, dtype=np.float64).copy(),
                                   base_ang_vel=np.asarray(omega_b, dtype=np.float64).copy())


def make_estimator(name: str, model: RobotModel, dt: float = 0.001):
    """'ground_truth' or 'kalman'."""
    if name == "ground_truth":
        return GroundTruthEstimator()
    if name == "kalman":
        return KalmanEstimator(model, KalmanConfig(dt=dt))
    raise ValueError(f"unknown estimator {name!r}; choose 'ground_truth' or 'kalman'")
