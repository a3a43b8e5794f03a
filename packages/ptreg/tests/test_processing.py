"""Processing functions on plain arrays: normals, downsampling, hidden points, segmentation, metrics."""

import numpy as np
import pytest

from ptreg import (
    chamfer_distance,
    downsample_to_count,
    estimate_normals,
    farthest_point_sample,
    hidden_point_removal,
    mean_flow_error,
    rotation_error_deg,
    segment_objects,
    segment_plane,
    translation_error,
    voxel_downsample,
)
from ptreg.geometry import axis_angle_to_matrix, make_transform


def sphere(n=2000, radius=0.05, seed=0):
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    return radius * d / np.linalg.norm(d, axis=1, keepdims=True)


def test_normals_face_the_camera_or_point_outward():
    points = sphere()
    camera = np.array([0.4, 0.0, 0.2])
    visible = points[hidden_point_removal(points, camera)]
    normals = estimate_normals(visible, camera_position=camera, radius=0.01)
    assert np.all(np.einsum("ij,ij->i", normals, camera - visible) > 0)
    outward = estimate_normals(points, radius=0.01)
    radial = points / np.linalg.norm(points, axis=1, keepdims=True)
    assert np.mean(np.einsum("ij,ij->i", outward, radial)) > 0.98


def test_hidden_point_removal_keeps_the_near_half():
    points = sphere()
    camera = np.array([0.5, 0.0, 0.0])
    visible = hidden_point_removal(points, camera)
    assert 0.3 * len(points) < len(visible) < 0.6 * len(points)
    assert np.all(points[visible, 0] > -0.01)


@pytest.mark.parametrize("cloud", ["ground_plane", "clusters", "lattice_with_ties", "line"])
def test_bucketed_farthest_point_sampling_picks_exactly_what_the_plain_pass_picks(cloud):
    """Large clouds take the bucketed kernel; its picks must be the plain kernel's, index for index (ties too)."""
    from ptreg.processing import _BUCKETED_MIN_POINTS, _farthest_point_kernel

    rng = np.random.default_rng(0)
    points = {
        "ground_plane": np.c_[rng.uniform(-0.6, 0.6, (30000, 2)), rng.normal(0.0, 1e-3, 30000)],
        "clusters": np.concatenate([rng.normal(c, 0.02, (2000, 3)) for c in rng.uniform(-1, 1, (4, 3))]),
        "lattice_with_ties": np.stack(np.meshgrid(np.arange(70), np.arange(70), [0.0, 1.0]), -1).reshape(-1, 3) * 0.01,
        "line": np.c_[np.linspace(0.0, 1.0, 6000), np.zeros(6000), np.zeros(6000)],
    }[cloud]
    assert len(points) >= _BUCKETED_MIN_POINTS
    for seed in (0, 1):
        start = int(np.random.default_rng(seed).integers(len(points)))
        expected = _farthest_point_kernel(np.ascontiguousarray(points), 300, start)
        np.testing.assert_array_equal(farthest_point_sample(points, 300, seed=seed), expected)


def test_farthest_point_sampling_spreads_and_is_seeded():
    points = sphere()
    idx = farthest_point_sample(points, 100, seed=3)
    assert len(np.unique(idx)) == 100
    assert np.array_equal(idx, farthest_point_sample(points, 100, seed=3))
    random_idx = np.random.default_rng(0).choice(len(points), 100, replace=False)
    def min_gap(i):
        d = np.linalg.norm(points[i][:, None] - points[i][None], axis=2)
        return np.min(d + np.eye(len(i)))
    assert min_gap(idx) > 2 * min_gap(random_idx)


@pytest.mark.parametrize("method", ["fps", "random", "voxel"])
def test_downsample_to_exact_count_and_pads(method):
    points = sphere(1000)
    idx = downsample_to_count(points, 300, seed=0, method=method)
    assert idx.shape == (300,) and len(np.unique(idx)) == 300
    padded = downsample_to_count(points[:50], 120, seed=0, method=method)
    assert padded.shape == (120,) and set(padded) == set(range(50))


def test_voxel_downsample_reduces_density():
    points = sphere(5000)
    down = voxel_downsample(points, 0.01)
    assert 50 < len(down) < 1000 and down.shape[1] == 3


def scene(seed=0):
    rng = np.random.default_rng(seed)
    ground = np.column_stack([rng.uniform(-0.3, 0.3, 3000), rng.uniform(-0.3, 0.3, 3000), rng.normal(0, 0.0005, 3000)])
    box = rng.uniform([-0.03, -0.03, 0.006], [0.03, 0.03, 0.05], size=(600, 3)) + [0.1, 0.05, 0]
    far = rng.uniform([-0.02, -0.02, 0.006], [0.02, 0.02, 0.03], size=(200, 3)) + [-0.2, -0.2, 0]
    return np.vstack([ground, box, far]), 3000


def test_segment_plane_finds_the_ground():
    points, n_ground = scene()
    plane = segment_plane(points, distance_threshold=0.003, up=(0, 0, 1))
    assert abs(plane.plane[2]) > 0.999 and plane.plane[2] > 0
    assert len(plane.inliers) >= 0.98 * n_ground


def test_segment_objects_without_labels():
    points, n_ground = scene()
    seg = segment_objects(points)
    assert len(seg.clusters) == 2
    assert np.all(seg.object_indices >= n_ground) and np.all(seg.object_indices < n_ground + 600)
    assert len(seg.object_indices) > 550
    near = segment_objects(points, reference_point=(-0.2, -0.2, 0.0))
    assert np.all(near.object_indices >= n_ground + 600)


def test_metrics_known_values():
    R = axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), np.radians(30))
    assert rotation_error_deg(R, np.eye(3)) == pytest.approx(30.0, abs=1e-6)
    assert translation_error([0.0, 0.0, 0.0], [0.0, 0.03, 0.04]) == pytest.approx(0.05)
    a = sphere(500)
    assert chamfer_distance(a, a) == 0.0
    assert chamfer_distance(a, a + [0.0, 0.0, 0.001]) == pytest.approx(0.001, rel=0.2)
    T = make_transform(np.eye(3), [0.02, 0.0, 0.0])
    assert mean_flow_error(a, T, np.eye(4)) == pytest.approx(0.02)
