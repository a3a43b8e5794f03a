"""Goal flow, reward and success (paper, Appendix "Reward Definition")."""

from __future__ import annotations

import numpy as np

import pcpolicy
from legmanip.geometry import invert, transform_points


def relative_goal_transform(object_pose: np.ndarray, goal_pose: np.ndarray) -> np.ndarray:
    """Returns T_goal_current (4x4, world): the motion that carries the object from its pose to its goal.

    Args:
      object_pose: (4, 4) T_world_object now.
      goal_pose: (4, 4) T_world_object at the goal.
    """
    return goal_pose @ invert(object_pose)


def relative_goal_base(base_pose: np.ndarray, object_pose: np.ndarray, goal_pose: np.ndarray) -> np.ndarray:
    """Returns T_goal_current expressed in the robot's base frame (4x4).

    Args:
      base_pose: (4, 4) T_world_base when the object is observed.
      object_pose: (4, 4) T_world_object then.
      goal_pose: (4, 4) T_world_object at the goal.
    """
    return invert(base_pose) @ relative_goal_transform(object_pose, goal_pose) @ base_pose


def goal_flow(points: np.ndarray, relative_goal: np.ndarray) -> np.ndarray:
    """Returns the per-point goal flow `T_goal_current · x − x`, (N, 3), in the frame of `points`.

    Args:
      points: (N, 3) object points, in some frame F (m).
      relative_goal: (4, 4) T_goal_current expressed in that same frame F.
    """
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points must have shape (N, 3), got {points.shape}")
    if not np.all(np.isfinite(points)) or not np.all(np.isfinite(relative_goal)):
        raise ValueError("goal_flow got non-finite points or transform")
    return transform_points(relative_goal, points) - points


def mean_flow(model_points: np.ndarray, object_pose: np.ndarray, goal_pose: np.ndarray) -> float:
    """Returns the mean distance (m) between the object's points at its pose and at its goal.

    Args:
      model_points: (N, 3) points on the object's surface in its own frame (m).
      object_pose: (4, 4) T_world_object now.
      goal_pose: (4, 4) T_world_object at the goal.
    """
    current = transform_points(object_pose, model_points)
    goal = transform_points(goal_pose, model_points)
    return float(np.mean(np.linalg.norm(goal - current, axis=1)))


def box_surface_points(size: tuple[float, float, float], n: int = 600, seed: int = 0) -> np.ndarray:
    """Returns (n, 3) points spread over a box's surface, area-weighted, in the box frame (m)."""
    rng = np.random.default_rng(seed)
    half = np.asarray(size, dtype=float) / 2
    areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]]) * 2
    face_axis = rng.choice(3, size=n, p=areas / areas.sum())
    points = rng.uniform(-half, half, size=(n, 3))
    signs = rng.choice([-1.0, 1.0], size=n)
    points[np.arange(n), face_axis] = signs * half[face_axis]
    return points


def residual_tilt_deg(object_points: np.ndarray, flow: np.ndarray) -> float:
    """Returns the tilt (deg) still to be done (pcpolicy.goal_tilt_deg, the test the planner flips by): the angle by
    which the rotation that best carries the object points onto points + goal flow moves the vertical.

    Args:
      object_points: (N, 3) object points in the robot frame (z up), m.
      flow: (N, 3) their goal flow, same frame, m.
    """
    return pcpolicy.goal_tilt_deg(object_points, flow)
