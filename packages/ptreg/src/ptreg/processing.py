"""Point-cloud processing on plain (N, 3) arrays: normals, downsampling, hidden points, segmentation.

Every function takes float arrays in metres in whatever frame the caller uses (the robot base frame in
this system) and returns plain arrays or small frozen results; Open3D does the geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba
import numpy as np
import open3d as o3d

from ._checks import as_points, as_vector3, positive


def _cloud(points: np.ndarray) -> o3d.geometry.PointCloud:
    return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))


def estimate_normals(
    points,
    camera_position=None,
    radius: float = 0.01,
    max_nn: int = 30,
) -> np.ndarray:
    """Return unit normals (N, 3) of `points` (N, 3) from local plane fits (Open3D, hybrid radius/kNN).

    camera_position: (3,) in the points' frame; normals are flipped to face it (a partial view's
      surfaces face the camera that saw them). None: flip them to point away from the centroid, the
      outward choice for a full scan of a roughly star-shaped object.
    radius: neighbourhood radius in metres (1 cm suits 5-15 cm objects); max_nn: neighbour cap.
    """
    points = as_points(points)
    positive(radius, "radius")
    if int(max_nn) < 3:
        raise ValueError(f"max_nn must be >= 3, got {max_nn}")
    cloud = _cloud(points)
    cloud.estimate_normals(o3d.geometry.KDTreeSearchParamHybrid(radius=float(radius), max_nn=int(max_nn)))
    normals = np.asarray(cloud.normals).copy()
    if camera_position is not None:
        toward = as_vector3(camera_position, "camera_position") - points
    else:
        toward = points - points.mean(axis=0)
    flip = np.einsum("ij,ij->i", normals, toward) < 0
    normals[flip] *= -1.0
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    # Isolated points get no plane fit; give them the direction toward the camera / away from centre.
    degenerate = length[:, 0] < 1e-9
    if np.any(degenerate):
        fallback = toward[degenerate] / np.maximum(np.linalg.norm(toward[degenerate], axis=1, keepdims=True), 1e-12)
        normals[degenerate] = fallback
        length = np.linalg.norm(normals, axis=1, keepdims=True)
    return normals / np.maximum(length, 1e-12)


@numba.njit(cache=True, inline="always")
def _fold_pick(points: np.ndarray, distance: np.ndarray, i: int, x: float, y: float, z: float) -> float:
    """Folds the pick (x, y, z) into point i's nearest-pick squared distance and returns it. Both samplers use
    this one expression, which is what makes the bucketed one's picks identical to the plain one's."""
    dx, dy, dz = points[i, 0] - x, points[i, 1] - y, points[i, 2] - z
    d = min(distance[i], dx * dx + dy * dy + dz * dz)
    distance[i] = d
    return d


@numba.njit(cache=True)
def _farthest_point_kernel(points: np.ndarray, count: int, start: int) -> np.ndarray:
    total = points.shape[0]
    chosen = np.empty(count, dtype=np.int64)
    distance = np.full(total, np.inf)
    chosen[0] = start
    last = start
    for k in range(1, count):
        # One pass: fold the last pick into the nearest-pick distances and find the farthest point.
        x, y, z = points[last, 0], points[last, 1], points[last, 2]
        best, best_distance = 0, -1.0
        for i in range(total):
            d = _fold_pick(points, distance, i, x, y, z)
            if d > best_distance:
                best, best_distance = i, d
        chosen[k] = best
        last = best
    return chosen


_BUCKET_POINTS = 48  # target points per bucket of the bucketed sampler
_BUCKETED_MIN_POINTS = 4096  # below this the plain pass is as fast
_SKIP_MARGIN = 1.0 - 1e-9  # a bucket is skipped only when its box is farther than its max by more than rounding


@numba.njit(cache=True)
def _bucketed_farthest_point_kernel(points: np.ndarray, count: int, start: int, low: np.ndarray, cell: float,
                                    dims: np.ndarray) -> np.ndarray:
    """The plain kernel's picks, exactly, while updating only the buckets a new pick can change.

    Points are grouped by a grid (origin `low` (3,), edge `cell`, `dims` (3,) cells). A bucket whose bounding
    box lies farther from the new pick than the largest nearest-pick distance inside it cannot change (every
    distance there is already smaller), so it keeps its distances and its farthest point. Distances are computed
    by the plain kernel's expression (`_fold_pick`) and ties go to the lowest index, so the picks are identical.
    """
    total = points.shape[0]
    n_cells = dims[0] * dims[1] * dims[2]
    # Counting sort of point indices by cell; ascending indices within a cell
    cell_of = np.empty(total, dtype=np.int64)
    counts = np.zeros(n_cells + 1, dtype=np.int64)
    for i in range(total):
        c = 0
        for a in range(3):
            k = min(max(int((points[i, a] - low[a]) / cell), 0), dims[a] - 1)
            c = c * dims[a] + k
        cell_of[i] = c
        counts[c + 1] += 1
    for c in range(n_cells):
        counts[c + 1] += counts[c]
    order = np.empty(total, dtype=np.int64)
    fill = counts[:-1].copy()
    for i in range(total):
        order[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1

    # Per bucket: tight bounding box, largest nearest-pick distance and where it is
    box_low = np.full((n_cells, 3), np.inf)
    box_high = np.full((n_cells, 3), -np.inf)
    for i in range(total):
        c = cell_of[i]
        for a in range(3):
            box_low[c, a] = min(box_low[c, a], points[i, a])
            box_high[c, a] = max(box_high[c, a], points[i, a])
    bucket_max = np.full(n_cells, np.inf)
    bucket_arg = np.empty(n_cells, dtype=np.int64)
    for c in range(n_cells):
        bucket_arg[c] = order[counts[c]] if counts[c + 1] > counts[c] else -1

    distance = np.full(total, np.inf)
    chosen = np.empty(count, dtype=np.int64)
    chosen[0] = start
    last = start
    for k in range(1, count):
        x, y, z = points[last, 0], points[last, 1], points[last, 2]
        best, best_distance = -1, -1.0
        for c in range(n_cells):
            if counts[c + 1] == counts[c]:
                continue
            gx = max(box_low[c, 0] - x, 0.0, x - box_high[c, 0])
            gy = max(box_low[c, 1] - y, 0.0, y - box_high[c, 1])
            gz = max(box_low[c, 2] - z, 0.0, z - box_high[c, 2])
            gap2 = gx * gx + gy * gy + gz * gz
            if gap2 * _SKIP_MARGIN <= bucket_max[c]:
                top, top_distance = -1, -1.0
                for j in range(counts[c], counts[c + 1]):
                    i = order[j]
                    d = _fold_pick(points, distance, i, x, y, z)
                    if d > top_distance:
                        top, top_distance = i, d
                bucket_max[c] = top_distance
                bucket_arg[c] = top
            if bucket_max[c] > best_distance or (bucket_max[c] == best_distance and bucket_arg[c] < best):
                best, best_distance = bucket_arg[c], bucket_max[c]
        chosen[k] = best
        last = best
    return chosen


def farthest_point_sample(points, n: int, seed: int = 0) -> np.ndarray:
    """Return `n` indices (n,) into `points` (N, 3) chosen by farthest-point sampling from a seeded start.

    n must be <= N (use `downsample_to_count` to pad). Deterministic for a given seed; ties go to the lowest
    index. Clouds of 4096 points or more go through a bucketed pass that returns the same indices several times
    faster (a camera's ground plane: 71 000 points to 400 in ~30 ms instead of ~200 ms).
    """
    points = as_points(points, min_points=1)
    count = int(n)
    if count < 1 or count > len(points):
        raise ValueError(f"n must be in [1, {len(points)}] for a cloud of {len(points)} points, got {n}")
    rng = np.random.default_rng(seed)
    start = int(rng.integers(len(points)))
    # A compiled loop that returns indices: Open3D's sampler returns points, and mapping those back through a
    # k-d tree of the whole cloud cost more than the sampling itself.
    points = np.ascontiguousarray(points, dtype=np.float64)
    if len(points) < _BUCKETED_MIN_POINTS:
        return _farthest_point_kernel(points, count, start)
    low, cell, dims = _bucket_grid(points, max(1, len(points) // _BUCKET_POINTS))
    return _bucketed_farthest_point_kernel(points, count, start, low, cell, dims)


def _bucket_grid(points: np.ndarray, cells: int) -> tuple[np.ndarray, float, np.ndarray]:
    """Returns the origin (3,), edge (m) and cell counts (3,) of a cubic grid over `points` with about `cells`
    cells; a flat axis (a ground plane) gets one cell and the others share them."""
    low, high = points.min(axis=0), points.max(axis=0)
    extent = np.maximum(high - low, 1e-9)
    lo, hi = 1e-9, float(extent.max())  # bisect the edge: the cell count falls as the edge grows
    for _ in range(60):
        mid = np.sqrt(lo * hi)
        if np.prod(np.ceil(extent / mid)) > cells:
            lo = mid
        else:
            hi = mid
    dims = np.maximum(np.ceil(extent / hi), 1).astype(np.int64)
    return low.astype(np.float64), float(hi), dims


def voxel_downsample(points, voxel: float) -> np.ndarray:
    """Return the centroids (M, 3) of the occupied voxels of edge `voxel` metres (Open3D)."""
    points = as_points(points, min_points=1)
    positive(voxel, "voxel")
    return np.asarray(_cloud(points).voxel_down_sample(float(voxel)).points).copy()


def downsample_to_count(points, n: int, seed: int = 0, method: str = "fps") -> np.ndarray:
    """Return exactly `n` indices (n,) into `points` (N, 3).

    method: 'fps' (farthest-point), 'random' (without replacement), or 'voxel' (bisect a voxel size so
    that the voxel grid keeps about n cells, one point nearest each cell centroid, then trim/fill by FPS).
    Fewer than n points: every point once, then random repeats to reach n (pads by repetition).
    """
    points = as_points(points, min_points=1)
    count = int(n)
    if count < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    rng = np.random.default_rng(seed)
    total = len(points)
    if total <= count:
        extra = rng.integers(total, size=count - total)
        return np.concatenate([rng.permutation(total), extra]).astype(np.int64)
    if method == "fps":
        return farthest_point_sample(points, count, seed=seed)
    if method == "random":
        return np.sort(rng.choice(total, size=count, replace=False)).astype(np.int64)
    if method == "voxel":
        return _voxel_indices_to_count(points, count, seed)
    raise ValueError(f"unknown downsampling method {method!r}; use 'fps', 'random' or 'voxel'")


def _voxel_indices_to_count(points: np.ndarray, count: int, seed: int) -> np.ndarray:
    extent = float(np.max(np.ptp(points, axis=0)))
    low, high = extent * 1e-4, extent
    keep = np.arange(len(points))
    for _ in range(30):
        voxel = 0.5 * (low + high)
        keys = np.floor(points / voxel).astype(np.int64)
        _, first = np.unique(keys, axis=0, return_index=True)
        if len(first) >= count:
            keep, low = first, voxel
        else:
            high = voxel
        if len(first) == count:
            break
    keep = np.sort(keep)
    if len(keep) > count:
        keep = keep[farthest_point_sample(points[keep], count, seed=seed)]
    return np.sort(keep).astype(np.int64)


def hidden_point_removal(points, camera_position, radius: float | None = None) -> np.ndarray:
    """Return sorted indices (M,) of the points of `points` (N, 3) visible from `camera_position` (3,).

    Katz et al.'s spherical-flip operator (Open3D). radius: flip radius in metres; None uses 100x the
    cloud's extent from the camera, which keeps the surfaces that face the camera.
    """
    points = as_points(points)
    camera = as_vector3(camera_position, "camera_position")
    if radius is None:
        radius = 100.0 * float(np.max(np.linalg.norm(points - camera, axis=1)))
    positive(radius, "radius")
    _, visible = _cloud(points).hidden_point_removal(camera, float(radius))
    return np.sort(np.asarray(visible, dtype=np.int64))


@dataclass(frozen=True, kw_only=True)
class PlaneSegmentation:
    """A RANSAC plane fit: plane (4,) with a x + b y + c z + d = 0, unit normal; inlier indices (M,)."""

    plane: np.ndarray
    inliers: np.ndarray
    outliers: np.ndarray


def segment_plane(
    points,
    distance_threshold: float = 0.005,
    ransac_n: int = 3,
    num_iterations: int = 500,
    seed: int = 0,
    up=None,
) -> PlaneSegmentation:
    """Fit the dominant plane of `points` (N, 3) by RANSAC (Open3D) and split inliers from outliers.

    distance_threshold: inlier distance in metres. up: optional (3,) direction the plane normal is
    oriented to (e.g. (0, 0, 1) for a ground plane); None leaves Open3D's sign.
    """
    points = as_points(points)
    positive(distance_threshold, "distance_threshold")
    o3d.utility.random.seed(int(seed))
    plane, inliers = _cloud(points).segment_plane(float(distance_threshold), int(ransac_n), int(num_iterations))
    plane = np.asarray(plane, dtype=np.float64)
    plane /= np.linalg.norm(plane[:3])
    if up is not None and np.dot(plane[:3], as_vector3(up, "up")) < 0:
        plane = -plane
    inliers = np.sort(np.asarray(inliers, dtype=np.int64))
    mask = np.ones(len(points), dtype=bool)
    mask[inliers] = False
    return PlaneSegmentation(plane=plane, inliers=inliers, outliers=np.flatnonzero(mask))


@dataclass(frozen=True, kw_only=True)
class ObjectSegmentation:
    """Scene split: object point indices (M,), ground indices, per-point cluster labels (-1 noise/ground)."""

    object_indices: np.ndarray
    ground_indices: np.ndarray
    labels: np.ndarray
    plane: np.ndarray
    clusters: tuple[np.ndarray, ...]


def segment_objects(
    points,
    plane_threshold: float = 0.005,
    cluster_eps: float = 0.015,
    min_cluster_points: int = 10,
    min_height: float = 0.003,
    up=(0.0, 0.0, 1.0),
    reference_point=None,
    seed: int = 0,
) -> ObjectSegmentation:
    """Segment objects from a scene `points` (N, 3) without labels: RANSAC ground plane, then DBSCAN.

    Points within plane_threshold of the ground plane, or below min_height over it, are ground; the rest
    are clustered with DBSCAN (eps cluster_eps m, min_cluster_points). Clusters are sorted by size; the
    object is the largest cluster, or the one whose centroid is nearest `reference_point` (3,) if given.
    up: (3,) the world up direction in the points' frame, used to orient the plane.
    """
    points = as_points(points)
    positive(cluster_eps, "cluster_eps")
    ground = segment_plane(points, distance_threshold=plane_threshold, seed=seed, up=up)
    height = points @ ground.plane[:3] + ground.plane[3]
    above = np.flatnonzero(height > max(min_height, plane_threshold))
    labels = np.full(len(points), -1, dtype=np.int64)
    if len(above) == 0:
        raise ValueError("segment_objects: no points above the ground plane")
    cluster_ids = np.asarray(
        _cloud(points[above]).cluster_dbscan(float(cluster_eps), int(min_cluster_points)), dtype=np.int64
    )
    groups = [above[cluster_ids == k] for k in range(int(cluster_ids.max(initial=-1)) + 1)]
    groups = [g for g in groups if len(g) >= min_cluster_points]
    if not groups:
        raise ValueError("segment_objects: no cluster above the ground plane has enough points")
    groups.sort(key=len, reverse=True)
    for k, group in enumerate(groups):
        labels[group] = k
    if reference_point is not None:
        ref = as_vector3(reference_point, "reference_point")
        chosen = min(groups, key=lambda g: float(np.linalg.norm(points[g].mean(axis=0) - ref)))
    else:
        chosen = groups[0]
    ground_idx = np.flatnonzero(height <= max(min_height, plane_threshold))
    return ObjectSegmentation(
        object_indices=np.sort(chosen),
        ground_indices=ground_idx,
        labels=labels,
        plane=ground.plane,
        clusters=tuple(np.sort(g) for g in groups),
    )
