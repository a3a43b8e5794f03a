"""Object shapes for training and benchmarks, from installed packages only (never legsim's test objects).

Sources: Open3D primitives (boxes, cylinders, ellipsoids, cones, capsule-like unions, L-shapes) and the
convex-part meshes of PyBullet's `pybullet_data/random_urdfs`. By agreement with legsim (which builds its
37-object set from random_urdfs 000-099), ptreg uses only indices 100-999: 100-899 for training and
900-999 held out for evaluation. Every shape is a dense surface sample in metres, centred on its
bounding-box centre, with outward unit normals.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import open3d as o3d
from scipy.spatial import ConvexHull

TRAIN_URDF_INDICES = range(100, 900)
HELDOUT_URDF_INDICES = range(900, 1000)
RESERVED_FOR_LEGSIM = range(0, 100)
RANDOM_URDF_SCALE = 0.015  # the scale every random_urdfs URDF applies to its mesh


@dataclass(frozen=True, kw_only=True)
class Shape:
    """A surface sample of one object: points (P, 3) m in the object frame, outward normals (P, 3)."""

    name: str
    points: np.ndarray
    normals: np.ndarray

    @property
    def radius(self) -> float:
        """Radius in metres of the sample about its centroid."""
        return float(np.max(np.linalg.norm(self.points - self.points.mean(axis=0), axis=1)))


def random_urdfs_dir() -> str:
    """Return the directory of PyBullet's random_urdfs meshes."""
    import pybullet_data

    return os.path.join(pybullet_data.getDataPath(), "random_urdfs")


def _read_obj_parts(path: str) -> list[np.ndarray]:
    """Return the vertex arrays of each `o` object of a Wavefront file (vertex indices are global)."""
    vertices, parts, current = [], [], []
    with open(path) as handle:
        for line in handle:
            if line.startswith("v "):
                vertices.append([float(v) for v in line.split()[1:4]])
            elif line.startswith("f "):
                current.extend(int(tok.split("/")[0]) for tok in line.split()[1:])
            elif line.startswith("o ") and current:
                parts.append(current)
                current = []
    if current:
        parts.append(current)
    vertices = np.asarray(vertices, dtype=np.float64)
    return [vertices[np.unique(np.asarray(p)) - 1] for p in parts]


def _union_of_convex_parts(parts: list[np.ndarray], n_points: int, rng: np.random.Generator):
    """Sample the surface of a union of convex parts: sample each hull, drop points inside another."""
    hulls = []
    for part in parts:
        # Skip broken parts (random_urdfs/168 has NaN vertices) and flat ones qhull rejects.
        if len(part) < 4 or not np.all(np.isfinite(part)):
            continue
        try:
            hulls.append(ConvexHull(part))
        except Exception:  # noqa: BLE001 - qhull raises its own error type for degenerate input
            continue
    if not hulls:
        raise ValueError("no valid convex part in the mesh")
    areas = np.array([h.area for h in hulls])
    counts = np.maximum(1, np.round(n_points * 1.6 * areas / areas.sum()).astype(int))
    points, normals = [], []
    for hull, count in zip(hulls, counts, strict=True):
        tri = hull.points[hull.simplices]
        tri_area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
        pick = rng.choice(len(tri), size=count, p=tri_area / tri_area.sum())
        u, v = rng.random(count), rng.random(count)
        flip = u + v > 1
        u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
        t = tri[pick]
        points.append(t[:, 0] + u[:, None] * (t[:, 1] - t[:, 0]) + v[:, None] * (t[:, 2] - t[:, 0]))
        normals.append(hull.equations[pick, :3])  # outward facet normals
    points, normals = np.concatenate(points), np.concatenate(normals)
    owner = np.repeat(np.arange(len(hulls)), counts)
    outside = np.ones(len(points), dtype=bool)
    for k, hull in enumerate(hulls):
        inside = np.all(points @ hull.equations[:, :3].T + hull.equations[:, 3] < -1e-9, axis=1)
        outside &= ~(inside & (owner != k))
    points, normals = points[outside], normals[outside]
    keep = rng.choice(len(points), size=min(n_points, len(points)), replace=False)
    return points[keep], normals[keep]


def _centred(name: str, points: np.ndarray, normals: np.ndarray) -> Shape:
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    return Shape(name=name, points=(points - centre).astype(np.float64), normals=normals.astype(np.float64))


def random_urdf_shape(index: int, n_points: int = 3000, seed: int = 0, scale: float = RANDOM_URDF_SCALE) -> Shape:
    """Return random_urdfs mesh `index` (100-999; 000-099 are legsim's) sampled with n_points, in metres."""
    if not 0 <= int(index) <= 999:
        raise ValueError(f"random_urdfs index must be in 0..999, got {index}")
    if int(index) in RESERVED_FOR_LEGSIM:
        raise ValueError(f"random_urdfs {index:03d} is reserved for legsim's object set; ptreg uses 100-999")
    path = os.path.join(random_urdfs_dir(), f"{index:03d}", f"{index:03d}.obj")
    parts = [p * scale for p in _read_obj_parts(path)]
    points, normals = _union_of_convex_parts(parts, n_points, np.random.default_rng(seed))
    return _centred(f"random_urdfs/{index:03d}", points, normals)


def mesh_shape(mesh: o3d.geometry.TriangleMesh, name: str, n_points: int = 3000, seed: int = 0) -> Shape:
    """Return a uniform surface sample (with face normals) of an Open3D triangle mesh in metres."""
    if len(mesh.triangles) == 0:
        raise ValueError(f"mesh {name!r} has no triangles")
    o3d.utility.random.seed(int(seed))
    mesh.compute_triangle_normals()
    cloud = mesh.sample_points_uniformly(number_of_points=int(n_points), use_triangle_normal=True)
    points, normals = np.asarray(cloud.points), np.asarray(cloud.normals).copy()
    if not mesh.is_orientable() or not mesh.is_watertight():
        # Winding cannot be trusted: orient outward from the centroid instead.
        flip = np.einsum("ij,ij->i", normals, points - points.mean(axis=0)) < 0
        normals[flip] *= -1
    return _centred(name, points, normals)


def load_obj_shape(path: str, n_points: int = 3000, seed: int = 0) -> Shape:
    """Return a surface sample of the .obj mesh at `path` (vertices in metres)."""
    mesh = o3d.io.read_triangle_mesh(path)
    if len(mesh.triangles) == 0:
        raise ValueError(f"could not read any triangles from {path!r}")
    return mesh_shape(mesh, os.path.basename(path), n_points=n_points, seed=seed)


PRIMITIVE_KINDS = ("box", "cylinder", "ellipsoid", "cone", "lshape", "capsule", "wedge")


def primitive_shape(kind: str, rng: np.random.Generator, n_points: int = 3000) -> Shape:
    """Return a random primitive of `kind` (one of PRIMITIVE_KINDS), about 4-15 cm across.

    Each is a union of convex parts, so its surface sample has exact outward normals.
    """
    size = rng.uniform(0.04, 0.15, size=3)
    make = o3d.geometry.TriangleMesh

    def box(x, y, z, offset=(0.0, 0.0, 0.0)):
        return np.asarray(make.create_box(x, y, z).vertices) + np.asarray(offset)

    if kind == "box":
        parts = [box(*size)]
    elif kind == "cylinder":
        parts = [np.asarray(make.create_cylinder(radius=size[0] / 2, height=size[2], resolution=40).vertices)]
    elif kind == "ellipsoid":
        parts = [np.asarray(make.create_sphere(radius=1.0, resolution=20).vertices) * size / 2]
    elif kind == "cone":
        parts = [np.asarray(make.create_cone(radius=size[0] / 2, height=size[2], resolution=40).vertices)]
    elif kind == "capsule":
        radius = size[0] / 3
        sphere = np.asarray(make.create_sphere(radius=radius, resolution=15).vertices)
        cylinder = np.asarray(make.create_cylinder(radius=radius, height=size[2], resolution=30).vertices)
        parts = [cylinder, sphere + (0, 0, size[2] / 2), sphere - (0, 0, size[2] / 2)]
    elif kind == "lshape":
        parts = [box(size[0], size[1] * 0.4, size[2]), box(size[0] * 0.4, size[1], size[2] * rng.uniform(0.4, 1.0))]
    elif kind == "wedge":
        x, y, z = size
        parts = [np.array([[0, 0, 0], [x, 0, 0], [x, y, 0], [0, y, 0], [0, 0, z], [0, y, z]], dtype=float)]
    else:
        raise ValueError(f"unknown primitive {kind!r}; choose from {PRIMITIVE_KINDS}")
    points, normals = _union_of_convex_parts(parts, n_points, rng)
    return _centred(f"primitive/{kind}", points, normals)
