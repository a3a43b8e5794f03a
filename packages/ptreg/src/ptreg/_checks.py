"""Input validation shared by every public function: clear errors instead of garbage results."""

from __future__ import annotations

import numpy as np

MIN_POINTS = 10


def as_points(points, name: str = "points", *, min_points: int = MIN_POINTS) -> np.ndarray:
    """Return `points` as a C-contiguous float64 (N, 3) array, or raise naming the problem."""
    if points is None:
        raise ValueError(f"{name} is None; expected an (N, 3) array of points")
    array = np.asarray(points)
    if not np.issubdtype(array.dtype, np.number) or np.issubdtype(array.dtype, np.complexfloating):
        raise TypeError(f"{name} must hold real numbers, got dtype {array.dtype}")
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {array.shape}")
    if array.shape[0] == 0:
        raise ValueError(f"{name} is empty (0 points)")
    if not np.all(np.isfinite(array)):
        bad = int(np.count_nonzero(~np.isfinite(array).all(axis=1)))
        raise ValueError(f"{name} contains NaN or infinite values ({bad} of {array.shape[0]} points)")
    if array.shape[0] < min_points:
        raise ValueError(f"{name} has {array.shape[0]} points; at least {min_points} are needed")
    return np.ascontiguousarray(array, dtype=np.float64)


def as_normals(normals, n_points: int, name: str = "normals") -> np.ndarray:
    """Return `normals` as float64 (N, 3) unit vectors matching `n_points`, or raise."""
    if normals is None:
        raise ValueError(f"{name} are required here but None was given")
    array = np.asarray(normals, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {array.shape}")
    if array.shape[0] != n_points:
        raise ValueError(f"{name} has {array.shape[0]} rows but the cloud has {n_points} points")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or infinite values")
    length = np.linalg.norm(array, axis=1, keepdims=True)
    if np.any(length < 1e-9):
        raise ValueError(f"{name} contains zero-length vectors")
    return np.ascontiguousarray(array / length)


def as_vector3(value, name: str) -> np.ndarray:
    """Return a finite float64 (3,) vector, or raise."""
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (3,):
        raise ValueError(f"{name} must have shape (3,), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return array


def as_transform(value, name: str = "transform") -> np.ndarray:
    """Return a finite float64 (4, 4) rigid transform, or raise."""
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (4, 4):
        raise ValueError(f"{name} must have shape (4, 4), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return array


def as_rotation(value, name: str = "rotation") -> np.ndarray:
    """Return a finite float64 (3, 3) matrix (a 4x4 transform's rotation block is accepted), or raise."""
    array = np.asarray(value, dtype=np.float64)
    if array.shape == (4, 4):
        array = array[:3, :3]
    if array.shape != (3, 3):
        raise ValueError(f"{name} must have shape (3, 3) or (4, 4), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return array


def positive(value: float, name: str) -> float:
    """Return `value` as a float if finite and > 0, or raise."""
    number = float(value)
    if not np.isfinite(number) or number <= 0:
        raise ValueError(f"{name} must be a finite positive number, got {value!r}")
    return number
