"""Compiled kinematics of four 3-joint serial legs, with constants read once from the pinocchio model.

The controller needs feet, foot Jacobians, the CoM and gravity torques every control tick. Asking pinocchio for
them costs mostly Python-binding overhead (one SE3 and one 6xN matrix object per foot), and numpy on such small
arrays is no faster (a few microseconds an operation); one numba kernel over the four chains takes a few
microseconds in all. `RobotModel` uses it when the URDF has the
usual legged shape (each leg three revolute joints in a chain from the trunk, the foot frame fixed to the last
link) and pinocchio's own algorithms otherwise; the tests hold the two to the same numbers.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = ["ChainKinematics"]

_AXES = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0)}


def _joint_axis(joint) -> np.ndarray | None:
    name = joint.shortname()
    if name in _AXES:
        return np.array(_AXES[name])
    if name == "JointModelRevoluteUnaligned":
        axis = np.asarray(joint.extract().axis, dtype=np.float64)
        return axis / np.linalg.norm(axis)
    return None


# Layout of the kernel's output buffer.
_FOOT_POS, _FOOT_VEL, _JAC, _COM, _TORQUES = slice(0, 12), slice(12, 24), slice(24, 60), slice(60, 63), slice(63, 75)
_OUT_SIZE = 75


@numba.njit(cache=True)
def _chain_kernel(q, dq, gravity, rot, trans, axes, masses, levers, feet, trunk_moment, total_mass):
    """See ChainKinematics.compute; constants as in ChainKinematics.__init__."""
    # One output buffer: numba boxes a single array far faster than a tuple of five.
    out = np.empty(_OUT_SIZE)
    foot_pos = out[_FOOT_POS].reshape(4, 3)
    foot_vel = out[_FOOT_VEL].reshape(4, 3)
    jac = out[_JAC].reshape(4, 3, 3)
    torques = out[_TORQUES]
    com = out[_COM]
    com[:] = trunk_moment
    origins = np.empty((3, 3))
    axes_b = np.empty((3, 3))
    link_com = np.empty((3, 3))
    frame = np.empty((3, 3))
    r = np.empty((3, 3))
    joint = np.empty((3, 3))
    p = np.empty(3)
    for leg in range(4):
        for a in range(3):
            p[a] = 0.0
            for b in range(3):
                r[a, b] = 1.0 if a == b else 0.0
        for j in range(3):
            # Joint frame before its rotation: parent frame times the fixed placement.
            for a in range(3):
                p_a = p[a]
                for b in range(3):
                    p_a += r[a, b] * trans[leg, j, b]
                origins[j, a] = p_a
                for b in range(3):
                    frame[a, b] = r[a, 0] * rot[leg, j, 0, b] + r[a, 1] * rot[leg, j, 1, b] \
                        + r[a, 2] * rot[leg, j, 2, b]
            for a in range(3):
                p[a] = origins[j, a]
            x, y, z = axes[leg, j, 0], axes[leg, j, 1], axes[leg, j, 2]
            for a in range(3):
                axes_b[j, a] = frame[a, 0] * x + frame[a, 1] * y + frame[a, 2] * z
            # Rodrigues: R(q) = I + sin q K + (1 - cos q) K^2, K the axis' cross-product matrix.
            angle = q[3 * leg + j]
            s, c1 = np.sin(angle), 1.0 - np.cos(angle)
            joint[0, 0], joint[0, 1], joint[0, 2] = 1.0 - c1 * (y * y + z * z), -s * z + c1 * x * y, s * y + c1 * x * z
            joint[1, 0], joint[1, 1], joint[1, 2] = s * z + c1 * x * y, 1.0 - c1 * (x * x + z * z), -s * x + c1 * y * z
            joint[2, 0], joint[2, 1], joint[2, 2] = -s * y + c1 * x * z, s * x + c1 * y * z, 1.0 - c1 * (x * x + y * y)
            for a in range(3):
                for b in range(3):
                    r[a, b] = frame[a, 0] * joint[0, b] + frame[a, 1] * joint[1, b] + frame[a, 2] * joint[2, b]
            for a in range(3):
                link_com[j, a] = p[a] + r[a, 0] * levers[leg, j, 0] + r[a, 1] * levers[leg, j, 1] \
                    + r[a, 2] * levers[leg, j, 2]
        for a in range(3):
            foot_pos[leg, a] = p[a] + r[a, 0] * feet[leg, 0] + r[a, 1] * feet[leg, 1] + r[a, 2] * feet[leg, 2]
        # Revolute joints: d foot / d q_j = axis_j x (foot - origin_j).
        for j in range(3):
            dx = foot_pos[leg, 0] - origins[j, 0]
            dy = foot_pos[leg, 1] - origins[j, 1]
            dz = foot_pos[leg, 2] - origins[j, 2]
            ux, uy, uz = axes_b[j, 0], axes_b[j, 1], axes_b[j, 2]
            jac[leg, 0, j] = uy * dz - uz * dy
            jac[leg, 1, j] = uz * dx - ux * dz
            jac[leg, 2, j] = ux * dy - uy * dx
        for a in range(3):
            foot_vel[leg, a] = jac[leg, a, 0] * dq[3 * leg] + jac[leg, a, 1] * dq[3 * leg + 1] \
                + jac[leg, a, 2] * dq[3 * leg + 2]
        # Gravity torque of joint j: -g . (axis_j x (first moment of its subtree - subtree mass * origin_j)).
        mx = my = mz = 0.0
        m_sub = 0.0
        for j in range(2, -1, -1):
            m = masses[leg, j]
            mx += m * link_com[j, 0]
            my += m * link_com[j, 1]
            mz += m * link_com[j, 2]
            m_sub += m
            lx, ly, lz = mx - m_sub * origins[j, 0], my - m_sub * origins[j, 1], mz - m_sub * origins[j, 2]
            ux, uy, uz = axes_b[j, 0], axes_b[j, 1], axes_b[j, 2]
            torques[3 * leg + j] = -(gravity[0] * (uy * lz - uz * ly) + gravity[1] * (uz * lx - ux * lz)
                                     + gravity[2] * (ux * ly - uy * lx))
        com[0] += mx
        com[1] += my
        com[2] += mz
    for a in range(3):
        com[a] /= total_mass
    return out


@numba.njit(cache=True)
def _leg_ik_kernel(target, q_first, q_second, leg, lower, upper, tol, max_iter, rot, trans, axes, masses, levers,
                   feet, trunk_moment, total_mass):
    """See ChainKinematics.leg_inverse_kinematics: the damped Gauss-Newton of RobotModel.inverse_kinematics
    from two seeds, with the kinematics of _chain_kernel. Returns (q_leg (3), foot (3), error) in one buffer."""
    zero = np.zeros(12)
    gravity = np.array([0.0, 0.0, -9.81])
    eye = np.eye(3)
    out = np.empty(7)
    best_error = np.inf
    for seed in range(2):
        q = (q_first if seed == 0 else q_second).copy()
        for j in range(3):
            q[3 * leg + j] = min(max(q[3 * leg + j], lower[j]), upper[j])
        for _ in range(max_iter):
            kin = _chain_kernel(q, zero, gravity, rot, trans, axes, masses, levers, feet, trunk_moment, total_mass)
            err = target - kin[3 * leg:3 * leg + 3]
            norm = np.sqrt(err[0] * err[0] + err[1] * err[1] + err[2] * err[2])
            if norm < tol:
                break
            jac = kin[24 + 9 * leg:33 + 9 * leg].reshape(3, 3)
            step = np.linalg.solve(jac.T @ jac + (1e-4 + 1e-2 * norm) * eye, jac.T @ err)
            for j in range(3):
                q[3 * leg + j] = min(max(q[3 * leg + j] + min(max(step[j], -0.5), 0.5), lower[j]), upper[j])
        kin = _chain_kernel(q, zero, gravity, rot, trans, axes, masses, levers, feet, trunk_moment, total_mass)
        foot = kin[3 * leg:3 * leg + 3]
        d = target - foot
        error = np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if error < best_error:
            best_error = error
            out[0:3] = q[3 * leg:3 * leg + 3]
            out[3:6] = foot
            out[6] = error
        if best_error < max(tol, 1e-3):
            break
    return out


class ChainKinematics:
    """Feet, Jacobians, CoM and gravity torques of four 3-joint legs on a trunk at the identity (base frame)."""

    def __init__(self, rot: np.ndarray, trans: np.ndarray, axes: np.ndarray, masses: np.ndarray,
                 levers: np.ndarray, foot_offsets: np.ndarray, trunk_mass: float, trunk_lever: np.ndarray):
        """Constants per leg and joint (leg, joint = 0..2 from the trunk):

        rot (4,3,3,3), trans (4,3,3): each joint's placement in its parent joint's frame; axes (4,3,3): unit
        rotation axes in the joint frame; masses (4,3), levers (4,3,3): link mass (kg) and CoM in the joint frame
        (m); foot_offsets (4,3): foot centre in the last joint's frame; trunk_mass, trunk_lever (3,).
        """
        self._constants = tuple(np.ascontiguousarray(a, dtype=np.float64)
                                for a in (rot, trans, axes, masses, levers, foot_offsets))
        self.total_mass = float(trunk_mass + np.sum(masses))
        self._trunk_moment = trunk_mass * np.asarray(trunk_lever, dtype=np.float64)

    @classmethod
    def from_pinocchio(cls, model, joint_ids: list[int], foot_frame_ids: list[int]) -> ChainKinematics | None:
        """Constants from a free-flyer pinocchio model, or None when the legs are not 3-joint revolute chains
        rooted at the trunk with each foot frame on the leg's last joint."""
        root = 1
        if model.joints[root].shortname() != "JointModelFreeFlyer":
            return None
        rot = np.zeros((4, 3, 3, 3))
        trans = np.zeros((4, 3, 3))
        axes = np.zeros((4, 3, 3))
        masses = np.zeros((4, 3))
        levers = np.zeros((4, 3, 3))
        feet = np.zeros((4, 3))
        counted = {root}
        for leg in range(4):
            chain = joint_ids[3 * leg:3 * leg + 3]
            parents = [root, chain[0], chain[1]]
            for j, (joint_id, parent) in enumerate(zip(chain, parents, strict=True)):
                if model.parents[joint_id] != parent:
                    return None
                axis = _joint_axis(model.joints[joint_id])
                if axis is None:
                    return None
                placement = model.jointPlacements[joint_id]
                rot[leg, j], trans[leg, j], axes[leg, j] = placement.rotation, placement.translation, axis
                inertia = model.inertias[joint_id]
                masses[leg, j], levers[leg, j] = inertia.mass, inertia.lever
                counted.add(joint_id)
            frame = model.frames[foot_frame_ids[leg]]
            if frame.parentJoint != chain[2]:
                return None
            # The foot centre: the frame's origin expressed in the last joint's frame.
            feet[leg] = frame.placement.translation
        # Any other moving joint would carry mass this model does not know about.
        if set(range(1, model.njoints)) != counted:
            return None
        trunk = model.inertias[root]
        return cls(rot, trans, axes, masses, levers, feet, float(trunk.mass), np.array(trunk.lever))

    def compute(self, q: np.ndarray, dq: np.ndarray, gravity: np.ndarray):
        """(foot_pos (4,3), foot_vel (4,3), jacobians (4,3,3), com (3,), gravity_torques (12,)) in the base
        frame for joint angles q (12,) and speeds dq (12,) (rad, rad/s) under gravity (3,) (base frame, m/s^2).
        Fresh arrays every call."""
        out = _chain_kernel(q, dq, gravity, *self._constants, self._trunk_moment, self.total_mass)
        return (out[_FOOT_POS].reshape(4, 3), out[_FOOT_VEL].reshape(4, 3), out[_JAC].reshape(4, 3, 3), out[_COM],
                out[_TORQUES])

    def leg_inverse_kinematics(self, leg: int, target: np.ndarray, q_first: np.ndarray, q_second: np.ndarray,
                               lower: np.ndarray, upper: np.ndarray, tol: float,
                               max_iter: int) -> tuple[np.ndarray, np.ndarray, float]:
        """(q_leg (3,), foot (3,), error m): leg `leg` (0..3) toward target (3,) (base frame, m) by damped
        Gauss-Newton within the leg's joint limits lower, upper (3,), from seed q_first (12,), then from
        q_second (12,) if the first ends farther than max(tol, 1 mm). One compiled call."""
        out = _leg_ik_kernel(target, q_first, q_second, int(leg), lower, upper, float(tol), int(max_iter),
                             *self._constants, self._trunk_moment, self.total_mass)
        return out[0:3], out[3:6], float(out[6])
