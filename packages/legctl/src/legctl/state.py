"""Robot state container and the rotation helpers the controller uses (quaternions are (w, x, y, z))."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

__all__ = [
    "RobotState",
    "quat_to_matrix",
    "matrix_to_quat",
    "quat_to_rpy",
    "rpy_to_matrix",
    "yaw_matrix",
    "skew",
    "cross3",
    "wrap_angle",
]


_SHAPES = {
    "base_pos": (3,), "base_quat": (4,), "base_lin_vel": (3,), "base_ang_vel": (3,), "q": (12,), "dq": (12,),
    "foot_contact": (4,), "foot_force": (4, 3), "imu_acc": (3,), "imu_gyro": (3,), "imu_quat": (4,),
}
_FLOAT_SHAPES = tuple((name, shape) for name, shape in _SHAPES.items() if name != "foot_contact")
_FLOAT64 = np.dtype(np.float64)
_BOOL = np.dtype(bool)


@dataclasses.dataclass(frozen=True, kw_only=True)
class RobotState:
    """One proprioceptive snapshot of the robot; field names match the simulator's state (legsim)."""

    time: float
    base_pos: np.ndarray  # (3,) world, m
    base_quat: np.ndarray  # (4,) w x y z, base->world
    base_lin_vel: np.ndarray  # (3,) world, m/s
    base_ang_vel: np.ndarray  # (3,) BASE frame, rad/s
    q: np.ndarray  # (12,) joint positions, rad, leg order FL FR RL RR x (abduction, hip, knee)
    dq: np.ndarray  # (12,) joint velocities, rad/s
    foot_contact: np.ndarray  # (4,) bool
    foot_force: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((4, 3)))  # (4,3) world, N
    imu_acc: np.ndarray = dataclasses.field(default_factory=lambda: np.array([0.0, 0.0, 9.81]))  # (3,) base
    imu_gyro: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(3))  # (3,) base, rad/s
    imu_quat: np.ndarray = dataclasses.field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))

    def __post_init__(self):
        # Runs every control tick: identity checks on dtype (float64 is a singleton) and one dot product for
        # finiteness keep it to a few microseconds; anything unusual takes the slow, converting path.
        fields = self.__dict__  # frozen dataclass without slots: writing here is how __init__ itself sets fields
        values = []
        for name, shape in _FLOAT_SHAPES:
            value = fields[name]
            if value.__class__ is not np.ndarray or value.dtype is not _FLOAT64:
                value = np.asarray(value, dtype=np.float64)
                fields[name] = value
            if value.shape != shape:
                raise ValueError(f"RobotState.{name} must have shape {shape}, got {value.shape}")
            values.append(value.ravel())
        contact = fields["foot_contact"]
        if contact.__class__ is not np.ndarray or contact.dtype is not _BOOL:
            contact = np.asarray(contact, dtype=bool)
            fields["foot_contact"] = contact
        if contact.shape != (4,):
            raise ValueError(f"RobotState.foot_contact must have shape (4,), got {contact.shape}")
        flat = np.concatenate(values)
        if not math.isfinite(float(flat @ flat) + self.time):
            bad = [n for n, _ in _FLOAT_SHAPES if not np.all(np.isfinite(getattr(self, n)))]
            raise ValueError(f"RobotState fields contain non-finite values: {bad or ['time']}")
        w, x, y, z = self.base_quat.tolist()
        norm = math.sqrt(w * w + x * x + y * y + z * z)
        if not 0.5 < norm < 1.5:
            raise ValueError(f"RobotState.base_quat is not a unit quaternion (norm {norm:.3f})")
        if abs(norm - 1.0) > 1e-12:
            fields["base_quat"] = self.base_quat / norm

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        """(3,3) rotation base->world."""
        return _unit_quat_to_matrix(*self.base_quat.tolist())

    @functools.cached_property
    def rpy(self) -> np.ndarray:
        """(3,) roll, pitch, yaw (ZYX convention), rad."""
        return rotation_to_rpy(self.rotation)

    @property
    def base_ang_vel_world(self) -> np.ndarray:
        """(3,) base angular velocity in the world frame, rad/s."""
        return self.rotation @ self.base_ang_vel


def _unit_quat_to_matrix(w: float, x: float, y: float, z: float) -> np.ndarray:
    # Plain float arithmetic: several times faster than numpy for one 3x3 (called every control step).
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def quat_to_matrix(quat: np.ndarray) -> np.ndarray:
    """(4,) w x y z -> (3,3) rotation matrix."""
    w, x, y, z = np.asarray(quat, dtype=np.float64) / np.linalg.norm(quat)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(rot: np.ndarray) -> np.ndarray:
    """(3,3) rotation matrix -> (4,) w x y z with w >= 0."""
    m = np.asarray(rot, dtype=np.float64)
    trace = np.trace(m)
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        quat = np.array([0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s])
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(max(1.0 + m[i, i] - m[j, j] - m[k, k], 1e-12))
        quat = np.empty(4)
        quat[0] = (m[k, j] - m[j, k]) / s
        quat[1 + i] = 0.25 * s
        quat[1 + j] = (m[j, i] + m[i, j]) / s
        quat[1 + k] = (m[k, i] + m[i, k]) / s
    if quat[0] < 0:
        quat = -quat
    return quat / np.linalg.norm(quat)


def quat_to_rpy(quat: np.ndarray) -> np.ndarray:
    """(4,) w x y z -> (3,) roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return rotation_to_rpy(quat_to_matrix(quat))


def rotation_to_rpy(m: np.ndarray) -> np.ndarray:
    """(3,3) rotation -> (3,) roll, pitch, yaw with R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r = np.asarray(m).tolist()  # plain floats: math is much faster than numpy on scalars
    pitch = math.asin(min(max(-r[2][0], -1.0), 1.0))
    return np.array([math.atan2(r[2][1], r[2][2]), pitch, math.atan2(r[1][0], r[0][0])])


def rpy_to_matrix(rpy: np.ndarray) -> np.ndarray:
    """(3,) roll, pitch, yaw -> (3,3) R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def yaw_matrix(yaw: float) -> np.ndarray:
    """(3,3) rotation about world z by yaw (rad)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def skew(v: np.ndarray) -> np.ndarray:
    """(3,) -> (3,3) cross-product matrix, skew(a) @ b = a x b."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for two (3,) vectors (numpy.cross is slow on single vectors)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def wrap_angle(angle: float) -> float:
    """Wrap an angle to (-pi, pi]."""
    return float((angle + math.pi) % (2 * math.pi) - math.pi)
