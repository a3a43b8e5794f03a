"""Small SE(3) helpers on numpy arrays (4x4 homogeneous transforms, T_a_b maps points in b to a)."""

from __future__ import annotations

import itertools

import numpy as np


def make_transform(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    """Return the (4, 4) transform with rotation (3, 3) and translation (3,)."""
    transform = np.eye(4)
    transform[:3, :3] = rotation
    transform[:3, 3] = translation
    return transform


def apply_transform(transform: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Return points (N, 3) mapped by transform (4, 4)."""
    return points @ transform[:3, :3].T + transform[:3, 3]


def invert_transform(transform: np.ndarray) -> np.ndarray:
    """Return the inverse of a rigid (4, 4) transform."""
    rotation = transform[:3, :3]
    return make_transform(rotation.T, -rotation.T @ transform[:3, 3])


def axis_angle_to_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    """Return the (3, 3) rotation by `angle` rad about the unit `axis` (3,) (Rodrigues)."""
    axis = np.asarray(axis, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def rotation_about_point(rotation: np.ndarray, point: np.ndarray) -> np.ndarray:
    """Return the (4, 4) transform rotating by `rotation` (3, 3) about `point` (3,)."""
    return make_transform(rotation, point - rotation @ point)


def random_rotation(rng: np.random.Generator, max_angle: float | None = None) -> np.ndarray:
    """Return a (3, 3) rotation: uniform on SO(3), or a uniform axis with angle uniform in [0, max_angle] rad."""
    if max_angle is None:
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        return quaternion_to_matrix(quat)
    axis = rng.normal(size=3)
    return axis_angle_to_matrix(axis, rng.uniform(0.0, max_angle))


def quaternion_to_matrix(quat: np.ndarray) -> np.ndarray:
    """Return the (3, 3) rotation of a unit quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(quat, dtype=np.float64) / np.linalg.norm(quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def cube_rotations() -> np.ndarray:
    """Return the 24 proper rotations of the cube group as a (24, 3, 3) array (identity first)."""
    rotations = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            matrix = np.zeros((3, 3))
            for row, (col, sign) in enumerate(zip(perm, signs, strict=True)):
                matrix[row, col] = sign
            if np.linalg.det(matrix) > 0:
                rotations.append(matrix)
    rotations.sort(key=lambda m: -np.trace(m))  # identity (trace 3) first
    return np.stack(rotations)


def random_rotation_set(count: int, seed: int) -> np.ndarray:
    """Return `count` uniform random rotations (count, 3, 3), as in the paper's 6 random rotations."""
    rng = np.random.default_rng(seed)
    return np.stack([random_rotation(rng) for _ in range(count)])


def rotation_set(name: str, seed: int = 0) -> np.ndarray:
    """Return a named hypothesis rotation set: 'random6' (6 uniform random, paper) or 'cube24'."""
    if name == "cube24":
        return cube_rotations()
    if name.startswith("random") and name[6:].isdigit() and int(name[6:]) >= 1:
        return random_rotation_set(int(name[6:]), seed)
    raise ValueError(f"unknown rotation set {name!r}; use 'random6' (or 'randomK') or 'cube24'")
