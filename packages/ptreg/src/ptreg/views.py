"""Synthetic egocentric views: a partial, noisy depth-camera view of a shape, and registration cases."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import apply_transform, axis_angle_to_matrix, make_transform, random_rotation
from .processing import hidden_point_removal
from .shapes import Shape


@dataclass(frozen=True, kw_only=True)
class PartialView:
    """Visible points (M, 3) m in the world frame, the camera position (3,), indices into the posed shape."""

    points: np.ndarray
    camera_position: np.ndarray
    visible: np.ndarray


def render_partial_view(
    posed_points: np.ndarray,
    rng: np.random.Generator,
    *,
    distance: tuple[float, float] = (0.3, 0.6),
    elevation_deg: tuple[float, float] = (20.0, 70.0),
    depth_noise: float = 0.001,
    crop_probability: float = 0.0,
    min_kept_fraction: float = 0.5,
) -> PartialView:
    """Look at posed_points (P, 3) from a random camera and keep what it sees.

    The camera sits `distance` m (uniform range) from the centroid at an elevation (deg, uniform range)
    above the horizontal, like the Go1's head camera looking down at an object on the ground. Hidden
    points are removed (Katz HPR), depth noise (std `depth_noise` m) moves points along the viewing
    rays, and with `crop_probability` a random plane near the centroid cuts the view (keeping at least
    `min_kept_fraction` of it), mimicking occlusion and segmentation cuts.
    """
    centre = posed_points.mean(axis=0)
    azimuth = rng.uniform(-np.pi, np.pi)
    elevation = np.radians(rng.uniform(*elevation_deg))
    direction = np.array([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])
    camera = centre + rng.uniform(*distance) * direction
    visible = hidden_point_removal(posed_points, camera)
    points = posed_points[visible]
    if depth_noise > 0:
        rays = points - camera
        rays /= np.linalg.norm(rays, axis=1, keepdims=True)
        points = points + rays * rng.normal(0.0, depth_noise, size=(len(points), 1))
    if crop_probability > 0 and rng.random() < crop_probability:
        normal = rng.normal(size=3)
        normal /= np.linalg.norm(normal)
        offset = rng.uniform(-0.3, 0.6) * float(np.max(np.linalg.norm(points - centre, axis=1)))
        keep = (points - centre) @ normal < offset
        if keep.sum() >= max(10, min_kept_fraction * len(points)):
            points, visible = points[keep], visible[keep]
    return PartialView(points=points, camera_position=camera, visible=visible)


def task_transform(rng: np.random.Generator, centre: np.ndarray, *, max_translation: float = 0.2) -> np.ndarray:
    """Return a (4, 4) goal-minus-current transform from the tasks' distribution, about `centre` (3,).

    Yaw uniform in +-180 deg about world z, a flip of -90, 0 or +90 deg (equal odds) about a random
    horizontal axis, and a translation of the centre uniform in a ball of radius max_translation m.
    """
    yaw = axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), rng.uniform(-np.pi, np.pi))
    flip_angle = np.radians(rng.choice([-90.0, 0.0, 90.0]))
    heading = rng.uniform(-np.pi, np.pi)
    flip = axis_angle_to_matrix(np.array([np.cos(heading), np.sin(heading), 0.0]), flip_angle)
    rotation = yaw @ flip
    step = rng.normal(size=3)
    step *= max_translation * rng.random() ** (1 / 3) / np.linalg.norm(step)
    return make_transform(rotation, centre + step - rotation @ centre)


@dataclass(frozen=True, kw_only=True)
class RegistrationCase:
    """One problem: partial source (N, 3) seen from camera_position, full target (M, 3), T_target_source."""

    name: str
    source: np.ndarray
    target: np.ndarray
    camera_position: np.ndarray
    target_normals: np.ndarray
    T_target_source: np.ndarray


def make_case(
    shape: Shape,
    rng: np.random.Generator,
    *,
    relative: str = "task",
    max_angle: float = np.pi,
    n_source: int = 400,
    n_target: int = 1000,
    depth_noise: float = 0.001,
    crop_probability: float = 0.0,
    distance: tuple[float, float] = (0.3, 0.6),
) -> RegistrationCase:
    """Build a registration case from a shape: a partial view at its current pose vs. its full scan moved.

    The current pose is a uniform random orientation with the object 0.3-0.6 m from the camera.
    relative: 'task' draws the goal from `task_transform`; 'bounded' draws a uniform axis with angle
    uniform up to max_angle rad about the centre and up to 20 cm of translation (for training).
    Source points are a random subset (n_source) of the view; target points an independent surface
    sample (n_target) of the full shape, so no point correspondences exist.
    """
    current = make_transform(random_rotation(rng), rng.normal(size=3) * 0.05)
    posed = apply_transform(current, shape.points)
    view = render_partial_view(
        posed, rng, distance=distance, depth_noise=depth_noise, crop_probability=crop_probability
    )
    source = view.points
    if len(source) > n_source:
        source = source[rng.choice(len(source), size=n_source, replace=False)]
    centre = posed.mean(axis=0)
    if relative == "task":
        delta = task_transform(rng, centre)
    elif relative == "bounded":
        rotation = random_rotation(rng, max_angle=max_angle)
        step = rng.normal(size=3)
        step *= 0.2 * rng.random() / np.linalg.norm(step)
        delta = make_transform(rotation, centre + step - rotation @ centre)
    else:
        raise ValueError(f"unknown relative-transform mode {relative!r}; use 'task' or 'bounded'")
    pick = rng.choice(len(shape.points), size=min(n_target, len(shape.points)), replace=False)
    goal = delta @ current
    target = apply_transform(goal, shape.points[pick])
    target_normals = shape.normals[pick] @ goal[:3, :3].T
    return RegistrationCase(
        name=shape.name,
        source=source,
        target=target,
        camera_position=view.camera_position,
        target_normals=target_normals,
        T_target_source=delta,
    )
