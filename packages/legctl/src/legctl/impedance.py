"""Cartesian impedance control of one leg and joint-limit handling (plain arrays)."""

from __future__ import annotations

import dataclasses

import numpy as np

__all__ = ["ImpedanceGains", "impedance_torques", "joint_limit_torques", "clip_torques", "JOINT_LIMIT_BUFFER"]

JOINT_LIMIT_BUFFER = 0.05  # rad inside each joint limit where the virtual end stop acts


@dataclasses.dataclass(frozen=True, kw_only=True)
class ImpedanceGains:
    """Cartesian stiffness (N/m) and damping (N s/m), diagonal; the paper's Kp diag(450), Kd diag(10)."""

    kp: tuple[float, float, float] = (450.0, 450.0, 450.0)
    kd: tuple[float, float, float] = (10.0, 10.0, 10.0)

    def __post_init__(self):
        if len(self.kp) != 3 or len(self.kd) != 3 or min(self.kp) < 0 or min(self.kd) < 0:
            raise ValueError(f"impedance gains must be three non-negative values each, got {self}")


def impedance_torques(jacobian: np.ndarray, foot_pos: np.ndarray, foot_vel: np.ndarray, pos_des: np.ndarray,
                      vel_des: np.ndarray, gains: ImpedanceGains, gravity_torques: np.ndarray | None = None,
                      force_ff: np.ndarray | None = None) -> np.ndarray:
    """tau (3,) = J^T (Kp (p_des - p) + Kd (v_des - v) + f_ff) + gravity compensation.

    jacobian: (3,3) d foot / d q_leg; foot_pos, foot_vel, pos_des, vel_des, force_ff: (3,) in the frame of the
    Jacobian (the base frame here), m, m/s, N; gravity_torques: (3,) N m that hold the leg against gravity.
    """
    force = np.asarray(gains.kp) * (np.asarray(pos_des) - foot_pos) + np.asarray(gains.kd) * (
        np.asarray(vel_des) - foot_vel)
    if force_ff is not None:
        force = force + force_ff
    tau = jacobian.T @ force
    if gravity_torques is not None:
        tau = tau + gravity_torques
    return tau


def joint_limit_torques(q: np.ndarray, dq: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                        buffer: float = JOINT_LIMIT_BUFFER, stiffness: float = 200.0,
                        damping: float = 2.0) -> np.ndarray:
    """Restoring torques (N m) that act only within `buffer` rad of a joint limit (a virtual end stop)."""
    below = np.maximum(lower + buffer - q, 0.0)
    above = np.maximum(q - (upper - buffer), 0.0)
    excess = below - above
    return stiffness * excess - damping * dq * (excess != 0.0)


def clip_torques(tau: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """Clip torques to +-limits; non-finite torques are an error, never applied."""
    tau = np.asarray(tau, dtype=np.float64)
    if not np.isfinite(tau @ tau):
        raise FloatingPointError(f"non-finite joint torques: {tau}")
    return np.minimum(np.maximum(tau, -limits), limits)
