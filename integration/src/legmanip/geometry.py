"""Small rigid-transform helpers on 4x4 matrices and (w, x, y, z) quaternions."""

from __future__ import annotations

import numpy as np


def quat_to_matrix(quat_wxyz: np.ndarray) -> np.ndarray:
    """Returns the 3x3 rotation of a unit quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float) / np.linalg.norm(quat_wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quat(rotation: np.ndarray) -> np.ndarray:
    """Returns the unit quaternion (w, x, y, z), w >= 0, of a 3x3 rotation."""
    m = np.asarray(rotation, dtype=float)
    trace = np.trace(m)
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def make_transform(rotation: np.ndarray | None = None, translation: np.ndarray | None = None) -> np.ndarray:
    """Returns the 4x4 homogeneous transform of a 3x3 rotation and a (3,) translation."""
    transform = np.eye(4)
    if rotation is not None:
        transform[:3, :3] = rotation
    if translation is not None:
        transform[:3, 3] = translation
    return transform


def rotation_about_axis(axis: str | np.ndarray, angle_rad: float) -> np.ndarray:
    """Returns the 3x3 rotation by `angle_rad` about 'x', 'y', 'z' or a (3,) axis."""
    if isinstance(axis, str):
        axis = {"x": np.array([1.0, 0, 0]), "y": np.array([0, 1.0, 0]), "z": np.array([0, 0, 1.0])}[axis]
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle_rad) * k + (1 - np.cos(angle_rad)) * (k @ k)


def transform_points(transform: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Returns (N, 3) points mapped by a 4x4 transform (T_a_b maps points in b to a)."""
    points = np.asarray(points)
    return points @ transform[:3, :3].T + transform[:3, 3]


def invert(transform: np.ndarray) -> np.ndarray:
    """Returns the inverse of a rigid 4x4 transform."""
    inverse = np.eye(4)
    inverse[:3, :3] = transform[:3, :3].T
    inverse[:3, 3] = -transform[:3, :3].T @ transform[:3, 3]
    return inverse


def yaw_of(rotation: np.ndarray) -> float:
    """Returns the heading (rad) of a 3x3 rotation: the angle of its x axis in the world xy plane."""
    return float(np.arctan2(rotation[1, 0], rotation[0, 0]))


def stand_pose_for(object_xy_world: np.ndarray, yaw_rad: float,
                   object_xy_base: tuple[float, float]) -> tuple[float, float, float]:
    """Returns the base pose (x, y, yaw) on the ground (world, m, rad) that, heading `yaw_rad`, puts an object at
    `object_xy_world` (2,) at `object_xy_base` (2,) in the base frame (m): where a walk should end."""
    rotation = rotation_about_axis("z", yaw_rad)[:2, :2]
    base_xy = np.asarray(object_xy_world, dtype=float)[:2] - rotation @ np.asarray(object_xy_base, dtype=float)
    return float(base_xy[0]), float(base_xy[1]), float(yaw_rad)


def planar_transform(x: float, y: float, yaw: float, z: float = 0.0) -> np.ndarray:
    """Returns the 4x4 transform of a pose on the ground plane: (x, y, z) and a yaw about z."""
    return make_transform(rotation_about_axis("z", yaw), np.array([x, y, z]))
