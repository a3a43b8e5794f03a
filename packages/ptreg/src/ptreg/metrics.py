"""Registration metrics on numpy arrays."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ._checks import as_points, as_rotation, as_transform, as_vector3


def rotation_error_deg(R_est, R_true) -> float:
    """Return the isotropic rotation error in degrees: the angle of R_true^T R_est ((3,3) or (4,4) inputs)."""
    R_est = as_rotation(R_est, "R_est")
    R_true = as_rotation(R_true, "R_true")
    cos = (np.trace(R_true.T @ R_est) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))


def translation_error(t_est, t_true) -> float:
    """Return the Euclidean translation error ||t_est - t_true|| in metres ((3,) vectors)."""
    return float(np.linalg.norm(as_vector3(t_est, "t_est") - as_vector3(t_true, "t_true")))


def chamfer_distance(a, b, bidirectional: bool = True) -> float:
    """Return the Chamfer distance in metres between clouds a (N, 3) and b (M, 3).

    Mean nearest-neighbour distance a->b, averaged with b->a when bidirectional (else one-sided, which
    suits a partial view a against a full scan b).
    """
    a = as_points(a, "a", min_points=1)
    b = as_points(b, "b", min_points=1)
    forward = float(np.mean(cKDTree(b).query(a)[0]))
    if not bidirectional:
        return forward
    return 0.5 * (forward + float(np.mean(cKDTree(a).query(b)[0])))


def mean_flow_error(points, T_est, T_true) -> float:
    """Return mean ||T_est x - T_true x|| over points x (N, 3), in metres (transforms (4, 4))."""
    points = as_points(points, min_points=1)
    T_est = as_transform(T_est, "T_est")
    T_true = as_transform(T_true, "T_true")
    diff = points @ (T_est[:3, :3] - T_true[:3, :3]).T + (T_est[:3, 3] - T_true[:3, 3])
    return float(np.mean(np.linalg.norm(diff, axis=1)))


def mean_flow(points, transform) -> float:
    """Return mean ||T x - x|| over points x (N, 3): the flow distance of a hypothesis, in metres."""
    return mean_flow_error(points, transform, np.eye(4))
