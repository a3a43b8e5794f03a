"""Cartesian impedance control of one leg and joint-limit handling (plain arrays)."""

from __future__ import annotations

import dataclasses
import functools
import math

import numba
import numpy as np

__all__ = ["ImpedanceGains", "impedance_torques", "joint_limit_torques", "clip_torques", "whole_body_torques",
           "one_leg_torques", "JOINT_LIMIT_BUFFER"]

JOINT_LIMIT_BUFFER = 0.05  # rad inside each joint limit where the virtual end stop acts
JOINT_LIMIT_STIFFNESS = 200.0  # N m / rad of the virtual end stop
JOINT_LIMIT_DAMPING = 2.0  # N m s / rad while inside the end-stop band


@dataclasses.dataclass(frozen=True, kw_only=True)
class ImpedanceGains:
    """Cartesian stiffness (N/m) and damping (N s/m), diagonal; the paper's Kp diag(450), Kd diag(10)."""

    kp: tuple[float, float, float] = (450.0, 450.0, 450.0)
    kd: tuple[float, float, float] = (10.0, 10.0, 10.0)

    def __post_init__(self):
        if len(self.kp) != 3 or len(self.kd) != 3 or min(self.kp) < 0 or min(self.kd) < 0:
            raise ValueError(f"impedance gains must be three non-negative values each, got {self}")

    @functools.cached_property
    def kp_array(self) -> np.ndarray:
        """(3,) stiffness, N/m."""
        return np.array(self.kp, dtype=np.float64)

    @functools.cached_property
    def kd_array(self) -> np.ndarray:
        """(3,) damping, N s/m."""
        return np.array(self.kd, dtype=np.float64)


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
                        buffer: float = JOINT_LIMIT_BUFFER, stiffness: float = JOINT_LIMIT_STIFFNESS,
                        damping: float = JOINT_LIMIT_DAMPING) -> np.ndarray:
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


@numba.njit(cache=True)
def _whole_body_kernel(jac, foot_pos, foot_vel, gravity_torques, rot, stance, stance_forces_w, body_vel_w,
                       stance_kd, foot_des_w, foot_vel_des_w, base_pos, base_lin_vel, omega_w, kp, kd, max_force,
                       q, dq, lower, upper, buffer, limit_stiffness, limit_damping, torque_limits):
    out = np.empty(24)  # tau (12), then the free legs' impedance forces (4 x 3, base frame; 0 for stance legs)
    body_vel_b = np.empty(3)
    for a in range(3):
        body_vel_b[a] = rot[0, a] * body_vel_w[0] + rot[1, a] * body_vel_w[1] + rot[2, a] * body_vel_w[2]
    force = np.empty(3)
    for leg in range(4):
        if stance[leg]:
            # MPC force feed-forward plus damping of the foot relative to the trunk.
            for a in range(3):
                f_b = rot[0, a] * stance_forces_w[leg, 0] + rot[1, a] * stance_forces_w[leg, 1] \
                    + rot[2, a] * stance_forces_w[leg, 2]
                force[a] = -f_b + stance_kd[a] * (-body_vel_b[a] - foot_vel[leg, a])
                out[12 + 3 * leg + a] = 0.0
        else:
            # Impedance about the desired foot motion, both taken from the world into the trunk frame.
            rx = foot_des_w[leg, 0] - base_pos[0]
            ry = foot_des_w[leg, 1] - base_pos[1]
            rz = foot_des_w[leg, 2] - base_pos[2]
            vx = foot_vel_des_w[leg, 0] - base_lin_vel[0] - (omega_w[1] * rz - omega_w[2] * ry)
            vy = foot_vel_des_w[leg, 1] - base_lin_vel[1] - (omega_w[2] * rx - omega_w[0] * rz)
            vz = foot_vel_des_w[leg, 2] - base_lin_vel[2] - (omega_w[0] * ry - omega_w[1] * rx)
            norm2 = 0.0
            for a in range(3):
                p_b = rot[0, a] * rx + rot[1, a] * ry + rot[2, a] * rz
                v_b = rot[0, a] * vx + rot[1, a] * vy + rot[2, a] * vz
                force[a] = kp[a] * (p_b - foot_pos[leg, a]) + kd[a] * (v_b - foot_vel[leg, a])
                norm2 += force[a] * force[a]
            if norm2 > max_force * max_force:
                scale = max_force / math.sqrt(norm2)
                for a in range(3):
                    force[a] *= scale
            for a in range(3):
                out[12 + 3 * leg + a] = force[a]
        for j in range(3):
            out[3 * leg + j] = gravity_torques[3 * leg + j] + jac[leg, 0, j] * force[0] + jac[leg, 1, j] * force[1] \
                + jac[leg, 2, j] * force[2]
    for i in range(12):
        # Virtual end stop within `buffer` of a joint limit (as joint_limit_torques), then the torque limits.
        excess = max(lower[i] + buffer - q[i], 0.0) - max(q[i] - (upper[i] - buffer), 0.0)
        if excess != 0.0:
            out[i] += limit_stiffness * excess - limit_damping * dq[i]
        out[i] = min(max(out[i], -torque_limits[i]), torque_limits[i])
    return out


def whole_body_torques(jacobians: np.ndarray, foot_pos: np.ndarray, foot_vel: np.ndarray,
                       gravity_torques: np.ndarray, rotation: np.ndarray, stance: np.ndarray,
                       stance_forces_world: np.ndarray, body_vel_world: np.ndarray, stance_kd: np.ndarray,
                       foot_des_world: np.ndarray, foot_vel_des_world: np.ndarray, base_pos: np.ndarray,
                       base_lin_vel: np.ndarray, omega_world: np.ndarray, kp: np.ndarray, kd: np.ndarray,
                       max_force: float, q: np.ndarray, dq: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                       torque_limits: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint torques (12,) for one control tick and the free legs' impedance forces (4,3), base frame, N.

    Stance legs: tau = J^T (-R^T f + Kd_stance (-R^T v_body - J dq)) + gravity, f (4,3) the MPC's ground
    reaction forces (world, N), v_body (3,) the body velocity reference (world, m/s). Free legs (stance False):
    tau = J^T F + gravity with F = Kp (p_des - p) + Kd (v_des - v), p_des and v_des (4,3) world references
    taken into the trunk frame (base_pos, base_lin_vel, omega_world (3,) world), |F| capped at max_force.
    Then the virtual end stops of joint_limit_torques and the torque limits. jacobians (4,3,3), foot_pos and
    foot_vel (4,3): base frame; rotation (3,3) base->world; kp, kd, stance_kd (3,); q, dq, lower, upper,
    torque_limits (12,). Raises FloatingPointError on a non-finite result.
    """
    out = _whole_body_kernel(jacobians, foot_pos, foot_vel, gravity_torques, rotation, stance, stance_forces_world,
                             body_vel_world, stance_kd, foot_des_world, foot_vel_des_world, base_pos, base_lin_vel,
                             omega_world, kp, kd, float(max_force), q, dq, lower, upper, JOINT_LIMIT_BUFFER,
                             JOINT_LIMIT_STIFFNESS, JOINT_LIMIT_DAMPING, torque_limits)
    if not math.isfinite(out @ out):
        raise FloatingPointError(f"non-finite joint torques: {out[:12]}")
    return out[:12], out[12:].reshape(4, 3)


@numba.njit(cache=True)
def _one_leg_kernel(jac, foot_pos, foot_vel, gravity_torques, q, dq, q_hold, hold_kp, hold_kd, leg, pos_des, vel_des,
                    kp, kd, lower, upper, buffer, limit_stiffness, limit_damping, torque_limits):
    tau = np.empty(12)
    for i in range(12):
        tau[i] = hold_kp * (q_hold[i] - q[i]) - hold_kd * dq[i] + gravity_torques[i]
    if leg >= 0:
        force = np.empty(3)
        for a in range(3):
            force[a] = kp[a] * (pos_des[a] - foot_pos[leg, a]) + kd[a] * (vel_des[a] - foot_vel[leg, a])
        for j in range(3):
            tau[3 * leg + j] = gravity_torques[3 * leg + j] + jac[leg, 0, j] * force[0] \
                + jac[leg, 1, j] * force[1] + jac[leg, 2, j] * force[2]
    for i in range(12):
        excess = max(lower[i] + buffer - q[i], 0.0) - max(q[i] - (upper[i] - buffer), 0.0)
        if excess != 0.0:
            tau[i] += limit_stiffness * excess - limit_damping * dq[i]
        if math.isfinite(tau[i]):  # a non-finite torque stays so, for the caller to refuse (clipping would hide it)
            tau[i] = min(max(tau[i], -torque_limits[i]), torque_limits[i])
    return tau


def one_leg_torques(jacobians: np.ndarray, foot_pos: np.ndarray, foot_vel: np.ndarray, gravity_torques: np.ndarray,
                    q: np.ndarray, dq: np.ndarray, q_hold: np.ndarray, hold_kp: float, hold_kd: float, leg: int,
                    pos_des: np.ndarray, vel_des: np.ndarray, gains: ImpedanceGains, lower: np.ndarray,
                    upper: np.ndarray, torque_limits: np.ndarray) -> np.ndarray:
    """Joint torques (12,) N m for one free leg under impedance and the other joints held by a joint PD.

    Every joint: tau = hold_kp (q_hold - q) - hold_kd dq + gravity; the free leg `leg` (0..3, or -1 for none)
    instead gets J^T (Kp (pos_des - p) + Kd (vel_des - v)) + gravity, as impedance_torques. Then the virtual end
    stops of joint_limit_torques and the torque limits, as clip_torques. jacobians (4,3,3), foot_pos and
    foot_vel (4,3), pos_des and vel_des (3,): base frame, m, m/s; q, dq, q_hold, gravity_torques, lower, upper,
    torque_limits (12,). One compiled pass: the proxy executor calls it every tick. Raises FloatingPointError on
    a non-finite result.
    """
    tau = _one_leg_kernel(jacobians, foot_pos, foot_vel, gravity_torques, q, dq, q_hold, float(hold_kp),
                          float(hold_kd), int(leg), pos_des, vel_des, gains.kp_array, gains.kd_array, lower, upper,
                          JOINT_LIMIT_BUFFER, JOINT_LIMIT_STIFFNESS, JOINT_LIMIT_DAMPING, torque_limits)
    if not math.isfinite(tau @ tau):
        raise FloatingPointError(f"non-finite joint torques: {tau}")
    return tau
