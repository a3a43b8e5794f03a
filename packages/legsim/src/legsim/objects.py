"""Object sets: the standard 37-object "multi" set (27 train / 10 test) and any directory of .obj meshes.

The multi set takes 34 meshes from PyBullet's ``pybullet_data/random_urdfs`` (installed with
pybullet) plus three primitives (a standing cylinder "bottle", a sphere-capped "pill", a "dome"). Each
object is the convex hull of its mesh, scaled so that its largest extent lies in 5-10 cm, turned so
that it rests on its most stable hull face (largest tipping margin), with uniform density; both
backends get the same hull and the same inertia. The split is fixed: :func:`multi_train_names` and
:func:`multi_test_names` list the names.

The rest rule scores a group of hull triangles whose normals agree within 0.8 degrees as one face, but a
rigid body stands on the vertices of one exact facet, so an object can rest with a smaller tipping
margin than the one that chose its face (blob062: 0.22 cm against 1.48 cm). :func:`resting_tip_margin`
gives the margin an object really has.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .scene import MeshObject, convex_hull_mesh, mesh_object_from_points, polyhedron_inertia, read_obj_vertices

DENSITY = 400.0
"""Uniform density of set objects, kg/m^3 (a light plastic or wooden toy), masses clipped to
[0.05, 0.4] kg."""

# Ids in pybullet_data/random_urdfs chosen once by `_choose_mesh_ids` (compact shapes: smallest hull
# extent >= 0.45 x largest), at the time with a largest-face rest rule. Fixed here so the set never
# drifts when the selection helper changes.
MULTI_MESH_IDS: tuple[int, ...] = (
    4, 8, 10, 12, 13, 17, 18, 19, 21, 22, 28, 29, 30, 31, 35, 40, 41, 42, 43, 44, 46, 49, 50, 53, 55, 56, 62,
    63, 65, 67, 71, 73, 76, 77,
)

PRIMITIVES: tuple[str, ...] = ("bottle", "pill", "dome")


def _size_of(index: int) -> float:
    """Largest extent of set object ``index``, m: spread over 5-10 cm by the golden ratio."""
    return 0.05 + 0.05 * ((index * 0.6180339887) % 1.0)


def _random_urdf_dir() -> Path:
    import pybullet_data

    return Path(pybullet_data.getDataPath()) / "random_urdfs"


def _rest_on_most_stable_face(points: np.ndarray) -> np.ndarray:
    """``points`` rotated so that their hull rests on its most stable face, centred on the hull's centre
    of mass (uniform density).

    A face is stable when the centre of mass projects inside it; the most stable one has the largest
    distance from that projection to the face's edges (the tipping margin). For a box that is its
    largest face.
    """
    from scipy.spatial import ConvexHull

    verts, faces = convex_hull_mesh(points)  # centred: the centre of mass is the origin
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    normals = np.cross(b - a, c - a)
    unit = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-15)
    best, best_margin = unit[0], -np.inf
    seen = np.zeros(len(faces), dtype=bool)
    for i, n in enumerate(unit):
        if seen[i]:
            continue
        coplanar = (unit @ n) > 0.9999
        seen |= coplanar
        face_pts = np.unique(faces[coplanar].ravel())
        # 2-D coordinates in the face plane; the centre of mass (origin) projects to (0, 0).
        e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        flat = np.stack([verts[face_pts] @ e1, verts[face_pts] @ e2], axis=1)
        if len(flat) < 3:
            continue
        try:
            polygon = ConvexHull(flat)
        except Exception:  # degenerate sliver face: never a resting face
            continue
        margin = float(np.min(-polygon.equations[:, 2]))  # distance of (0, 0) to each edge line
        if margin > best_margin:
            best, best_margin = n, margin
    down = np.array([0.0, 0.0, -1.0])
    axis = np.cross(best, down)
    s, cth = np.linalg.norm(axis), float(best @ down)
    if s < 1e-9:
        rot = np.eye(3) if cth > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        k = axis / s
        kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        rot = np.eye(3) + s * kx + (1 - cth) * kx @ kx
    return verts @ rot.T


def _normalise(points: np.ndarray, size: float) -> np.ndarray:
    extent = float(np.max(points.max(axis=0) - points.min(axis=0)))
    return points * (size / extent)


def _mass(verts: np.ndarray, faces: np.ndarray) -> float:
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0
    return float(np.clip(DENSITY * volume, 0.05, 0.4))


def _primitive_points(kind: str, size: float) -> np.ndarray:
    ring = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    circle = np.stack([np.cos(ring), np.sin(ring)], axis=1)
    if kind == "bottle":  # standing cylinder, height = size, diameter = 0.45 size
        r, h = 0.225 * size, size
        return np.concatenate([np.c_[r * circle, np.full(24, -h / 2)], np.c_[r * circle, np.full(24, h / 2)]])
    if kind == "pill":  # standing capsule: cylinder with hemispherical caps, height = size
        r = 0.22 * size
        half = size / 2 - r
        pts = []
        for lat in np.linspace(0, np.pi / 2, 6):
            for sign in (-1.0, 1.0):
                pts.append(np.c_[r * np.cos(lat) * circle, np.full(24, sign * (half + r * np.sin(lat)))])
        return np.concatenate(pts)
    if kind == "dome":  # hemisphere-capped short cylinder, width = size
        r = size / 2
        pts = [np.c_[r * circle, np.full(24, 0.0)]]
        for lat in np.linspace(0, np.pi / 2, 7)[1:]:
            pts.append(np.c_[r * np.cos(lat) * circle, np.full(24, 0.25 * size + r * np.sin(lat) * 0.6)])
        pts.append(np.c_[r * circle, np.full(24, 0.25 * size)])
        return np.concatenate(pts)
    raise ValueError(f"unknown primitive {kind!r}; known: {list(PRIMITIVES)}")


def _mesh_object(name: str, points: np.ndarray, size: float, source: str, upright: bool) -> MeshObject:
    pts = _normalise(points, size)
    if not upright:
        pts = _rest_on_most_stable_face(pts)
        pts = _normalise(pts, size)
    verts, faces = convex_hull_mesh(pts)
    return mesh_object_from_points(verts, name=name, mass=_mass(verts, faces), friction=0.5, source=source)


@dataclass(frozen=True, kw_only=True)
class ObjectSet:
    """A named collection of objects with a fixed train/test split."""

    name: str
    train: tuple[MeshObject, ...]
    test: tuple[MeshObject, ...]

    def split(self, split: str) -> tuple[MeshObject, ...]:
        """The objects of ``split`` ("train", "test" or "all")."""
        if split == "train":
            return self.train
        if split == "test":
            return self.test
        if split == "all":
            return self.train + self.test
        raise ValueError(f"unknown split {split!r}; choose 'train', 'test' or 'all'")


def _choose_mesh_ids(count: int, *, min_ratio: float = 0.45) -> tuple[int, ...]:
    """Scan random_urdfs in id order and keep the first ``count`` compact meshes (offline helper)."""
    chosen = []
    for idx in range(1000):
        path = _random_urdf_dir() / f"{idx:03d}" / f"{idx:03d}.obj"
        pts = _rest_on_most_stable_face(read_obj_vertices(path))
        extent = pts.max(axis=0) - pts.min(axis=0)
        if extent.min() >= min_ratio * extent.max() and extent[2] >= min_ratio * extent[:2].max():
            chosen.append(idx)
        if len(chosen) == count:
            break
    return tuple(chosen)


def _build_multi() -> ObjectSet:
    ids = MULTI_MESH_IDS or _choose_mesh_ids(34)
    objects: list[MeshObject] = []
    for k, kind in enumerate(PRIMITIVES):
        objects.append(_mesh_object(kind, _primitive_points(kind, 1.0), _size_of(k), f"primitive:{kind}", True))
    for j, idx in enumerate(ids):
        path = _random_urdf_dir() / f"{idx:03d}" / f"{idx:03d}.obj"
        objects.append(_mesh_object(f"blob{idx:03d}", read_obj_vertices(path), _size_of(len(PRIMITIVES) + j),
                                    str(path), False))
    by_name = {o.name: o for o in objects}
    train = tuple(by_name[n] for n in multi_train_names(ids))
    test = tuple(by_name[n] for n in multi_test_names(ids))
    return ObjectSet(name="multi", train=train, test=test)


def multi_train_names(ids: tuple[int, ...] | None = None) -> tuple[str, ...]:
    """The 27 training objects of the multi set: bottle, pill and the first 25 meshes."""
    ids = ids or MULTI_MESH_IDS or _choose_mesh_ids(34)
    return ("bottle", "pill", *(f"blob{i:03d}" for i in ids[:25]))


def multi_test_names(ids: tuple[int, ...] | None = None) -> tuple[str, ...]:
    """The 10 held-out objects of the multi set: dome and the last 9 meshes."""
    ids = ids or MULTI_MESH_IDS or _choose_mesh_ids(34)
    return ("dome", *(f"blob{i:03d}" for i in ids[25:34]))


@functools.lru_cache(maxsize=1)
def multi_object_set() -> ObjectSet:
    """The standard multi set (built once per process: ~1 s of hull computations; it is immutable)."""
    return _build_multi()


def object_set(name: str = "multi", split: str = "train") -> tuple[MeshObject, ...]:
    """Objects of a named set ("multi") or of a directory of .obj meshes (a path), for ``split``."""
    if name == "multi":
        return multi_object_set().split(split)
    if Path(name).is_dir():
        objects = load_object_dir(name)
        if split not in ("train", "test", "all"):
            raise ValueError(f"unknown split {split!r}; choose 'train', 'test' or 'all'")
        return objects
    raise ValueError(f"unknown object set {name!r}; known: ['multi'] or a directory of .obj files")


def load_object_dir(directory: str | Path, *, scale: float = 1.0, mass: float | None = None,
                    friction: float = 0.5) -> tuple[MeshObject, ...]:
    """Every ``*.obj`` in ``directory`` (sorted by name; vertices in metres times ``scale``) as a convex
    :class:`MeshObject` named after its file stem; mass from :data:`DENSITY` unless given."""
    directory = Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"object directory {directory} does not exist")
    files = sorted(directory.glob("*.obj"))
    if not files:
        raise ValueError(f"no .obj files in {directory}")
    objects = []
    for path in files:
        verts, faces = convex_hull_mesh(read_obj_vertices(path) * scale)
        obj = mesh_object_from_points(verts, name=path.stem, mass=mass if mass is not None else _mass(verts, faces),
                                      friction=friction, source=str(path))
        objects.append(obj)
    return tuple(objects)


def resting_tip_margin(obj: MeshObject, *, max_rolls: int = 100) -> float:
    """Returns the tipping margin (m) with which ``obj``, set down in its object frame, comes to rest.

    A rigid convex body stands on one exact hull facet. Starting from the lowest facet, while the centre
    of mass projects outside the facet it rolls over the edge it projects beyond onto the neighbouring
    facet (quasi-statically, as a slightly tilted base settles). The margin is the distance from the
    centre of mass's projection to the nearest edge of the facet it settles on: the lever arm with which
    gravity resists a tipping push. The facet need not be the lowest one in the object frame, so the
    object may settle a little tilted (under a degree for the multi set's near-flat bases).
    """
    com, _ = polyhedron_inertia(obj.vertex_array, obj.face_array, obj.mass)
    return _resting_margin(obj, com, max_rolls)


def _resting_margin(obj: MeshObject, com: np.ndarray, max_rolls: int) -> float:
    """:func:`resting_tip_margin` for a caller that has the centre of mass (3,), object frame, m, already."""
    from scipy.spatial import ConvexHull

    verts, faces = obj.vertex_array, obj.face_array
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    normals = np.cross(b - a, c - a)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    offsets = np.einsum("ij,ij->i", normals, a)
    by_edge: dict[tuple[int, int], list[int]] = {}
    for i, tri in enumerate(faces):
        for u, v in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            by_edge.setdefault((min(u, v), max(u, v)), []).append(i)
    scale = float(np.ptp(verts, axis=0).max())
    facet = int(np.argmin(normals[:, 2]))  # the outward normal closest to straight down
    for _ in range(max_rolls):
        n = normals[facet]
        on = np.flatnonzero(np.abs(verts @ n - offsets[facet]) <= 1e-9 * scale)  # the whole planar facet
        e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        flat = np.stack([(verts[on] - com) @ e1, (verts[on] - com) @ e2], axis=1)
        polygon = ConvexHull(flat)
        inside = -polygon.equations[:, 2]  # signed distance of the centre of mass to each edge line
        worst = int(np.argmin(inside))
        if inside[worst] >= 0.0:
            return float(inside.min())
        u, v = on[polygon.simplices[worst]]
        across = [t for t in by_edge[(min(u, v), max(u, v))] if normals[t] @ n < 1.0 - 1e-9]
        if not across:
            raise RuntimeError(f"{obj.name}: no facet across hull edge ({u}, {v}); is the mesh a closed hull?")
        facet = across[0]
    raise RuntimeError(f"{obj.name}: still rolling after {max_rolls} facets")


def with_pose(obj: MeshObject, position, quat=(1.0, 0.0, 0.0, 0.0)) -> MeshObject:
    """A copy of ``obj`` starting at ``position`` (3,) world, m, with orientation ``quat`` (w x y z)."""
    return replace(obj, position=tuple(float(p) for p in position), quat=tuple(float(q) for q in quat))


__all__ = ["ObjectSet", "load_object_dir", "multi_object_set", "object_set", "polyhedron_inertia", "with_pose"]
