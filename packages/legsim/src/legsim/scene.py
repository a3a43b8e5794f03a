"""Scenes: flat ground with a set friction, boxes and convex mesh objects (frozen dataclasses).

Friction rule (both backends): the Coulomb coefficient of a contact between A and B is
``friction_A * friction_B``. That is Bullet's native rule; the MuJoCo backend writes one explicit
contact pair per geom pair with that product, so both simulators use the same coefficient. The
ground's default friction is 1.0, so a contact with the ground uses the other body's friction
(0.8 for the Go1's feet, REFERENCES.md).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np


@dataclass(frozen=True, kw_only=True)
class BoxObject:
    """A rigid box; ``size`` are the full edge lengths (x, y, z), m."""

    name: str
    size: tuple[float, float, float] = (0.08, 0.08, 0.06)
    mass: float = 0.2
    friction: float = 0.5
    position: tuple[float, float, float] | None = None  # world, m; None: in front of the robot, resting
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)  # w x y z, object -> world
    rgba: tuple[float, float, float, float] = (0.85, 0.35, 0.2, 1.0)

    def half_height(self) -> float:
        """Height of the centre above the ground when resting on its face, m."""
        return float(self.size[2]) / 2.0


@dataclass(frozen=True, kw_only=True)
class MeshObject:
    """A rigid convex object: the convex hull of ``vertices`` (object frame, m, centred)."""

    name: str
    vertices: tuple[tuple[float, float, float], ...]
    faces: tuple[tuple[int, int, int], ...]
    mass: float = 0.2
    friction: float = 0.5
    position: tuple[float, float, float] | None = None
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    rgba: tuple[float, float, float, float] = (0.2, 0.55, 0.85, 1.0)
    source: str = ""  # where the mesh came from (file path or primitive recipe)

    def half_height(self) -> float:
        """Height of the origin above the ground when resting upright, m."""
        return float(-np.min(np.asarray(self.vertices)[:, 2]))

    @property
    def vertex_array(self) -> np.ndarray:
        """Hull vertices (V, 3) float64, object frame, m."""
        return np.asarray(self.vertices, dtype=np.float64)

    @property
    def face_array(self) -> np.ndarray:
        """Hull triangles (F, 3) int32, outward (counter-clockwise) winding."""
        return np.asarray(self.faces, dtype=np.int32)


SceneObject = BoxObject | MeshObject

DEFAULT_OBJECT_X = 0.45
"""Default object distance ahead of the trunk origin, m: the centre of the head camera's view."""


@dataclass(frozen=True, kw_only=True)
class SceneConfig:
    """Flat ground plus objects, and where the robot starts."""

    name: str = "flat"
    ground_friction: float = 1.0
    objects: tuple[SceneObject, ...] = ()
    robot_base_position: tuple[float, float, float] = (0.0, 0.0, 0.29)
    robot_base_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    robot_q: tuple[float, ...] | None = None  # None: standing q of the robot description

    def __post_init__(self):
        names = [o.name for o in self.objects]
        if len(set(names)) != len(names):
            raise ValueError(f"object names must be unique, got {names}")
        for reserved in ("ground", "robot"):
            if reserved in names:
                raise ValueError(f"object name {reserved!r} is reserved")
        if not np.isfinite(self.ground_friction) or self.ground_friction < 0:
            raise ValueError(f"ground_friction must be finite and >= 0, got {self.ground_friction}")

    def with_objects(self, *objects: SceneObject) -> SceneConfig:
        """A copy with ``objects`` instead of this scene's objects."""
        return replace(self, objects=tuple(objects))


def initial_object_pose(obj: SceneObject) -> tuple[np.ndarray, np.ndarray]:
    """Initial (position (3,), quat (4,) w x y z) of ``obj`` in the world frame."""
    if obj.position is not None:
        pos = np.asarray(obj.position, dtype=float)
    else:
        pos = np.array([DEFAULT_OBJECT_X, 0.0, obj.half_height()])
    quat = np.asarray(obj.quat, dtype=float)
    return pos, quat / np.linalg.norm(quat)


def convex_hull_mesh(points, *, center: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Convex hull of ``points`` (N, 3): (vertices (V, 3), triangles (F, 3) with outward winding).

    With ``center`` the hull is shifted so that its vertex centroid of volume sits at the origin.
    """
    from scipy.spatial import ConvexHull

    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 4:
        raise ValueError(f"need at least 4 points of shape (N, 3) for a hull, got {pts.shape}")
    hull = ConvexHull(pts)
    used = np.unique(hull.simplices)
    remap = -np.ones(len(pts), dtype=np.int64)
    remap[used] = np.arange(len(used))
    verts = pts[used]
    faces = remap[hull.simplices]
    # Orient every triangle outward (qhull's simplices have arbitrary winding).
    inner = verts.mean(axis=0)
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    normals = np.cross(b - a, c - a)
    flip = np.einsum("ij,ij->i", normals, a - inner) < 0
    faces[flip] = faces[flip][:, [0, 2, 1]]
    if center:
        verts = verts - _volume_centroid(verts, faces)
    return verts, faces.astype(np.int32)


def _volume_centroid(verts: np.ndarray, faces: np.ndarray) -> np.ndarray:
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    vol = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    return (vol[:, None] * (a + b + c) / 4.0).sum(axis=0) / vol.sum()


def polyhedron_inertia(verts, faces, mass: float) -> tuple[np.ndarray, np.ndarray]:
    """(centre of mass (3,), inertia tensor (3, 3) about it) of a closed, outward-wound triangle
    mesh of uniform density with total ``mass`` (kg); both backends receive these same numbers."""
    verts = np.asarray(verts, dtype=np.float64)
    faces = np.asarray(faces)
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    vol6 = np.einsum("ij,ij->i", a, np.cross(b, c))  # 6 x signed tetra volume (origin apex)
    volume = vol6.sum() / 6.0
    if volume <= 0:
        raise ValueError("mesh has no positive volume (is it closed and outward-wound?)")
    com = (vol6[:, None] * (a + b + c)).sum(axis=0) / (24.0 * volume)
    # Second moments of each tetrahedron (origin, a, b, c): integral of x_i x_j over its volume.
    s = a + b + c
    second = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            term = a[:, i] * a[:, j] + b[:, i] * b[:, j] + c[:, i] * c[:, j] + s[:, i] * s[:, j]
            second[i, j] = (vol6 * term).sum() / 120.0
    density = mass / volume
    second *= density
    inertia_origin = np.trace(second) * np.eye(3) - second
    # Parallel-axis theorem back to the centre of mass.
    inertia_com = inertia_origin - mass * (np.dot(com, com) * np.eye(3) - np.outer(com, com))
    return com, inertia_com


def read_obj_vertices(path: str | Path) -> np.ndarray:
    """Vertex positions (N, 3) of a Wavefront .obj file (units as stored)."""
    verts = []
    with open(path) as handle:
        for line in handle:
            if line.startswith("v "):
                verts.append([float(v) for v in line.split()[1:4]])
    if not verts:
        raise ValueError(f"no vertices in {path}")
    return np.asarray(verts, dtype=np.float64)


@functools.lru_cache(maxsize=256)
def _hull_of_file(path: str, scale: float, size: float | None) -> tuple[tuple, tuple]:
    pts = read_obj_vertices(path) * scale
    if size is not None:
        extent = float(np.max(pts.max(axis=0) - pts.min(axis=0)))
        pts = pts * (size / extent)
    verts, faces = convex_hull_mesh(pts)
    return tuple(map(tuple, verts.tolist())), tuple(map(tuple, faces.tolist()))


def mesh_object_from_obj(path: str | Path, *, name: str | None = None, scale: float = 1.0,
                         size: float | None = None, mass: float = 0.2, friction: float = 0.5,
                         **kwargs) -> MeshObject:
    """A :class:`MeshObject` from an .obj file: its convex hull, scaled by ``scale`` (or so that
    its largest extent equals ``size`` m), centred on its centroid."""
    path = Path(path)
    verts, faces = _hull_of_file(str(path.resolve()), float(scale), None if size is None else float(size))
    return MeshObject(name=name or path.stem, vertices=verts, faces=faces, mass=mass, friction=friction,
                      source=str(path), **kwargs)


def mesh_object_from_points(points, *, name: str, mass: float = 0.2, friction: float = 0.5,
                            source: str = "", **kwargs) -> MeshObject:
    """A :class:`MeshObject` that is the convex hull of ``points`` (N, 3), m."""
    verts, faces = convex_hull_mesh(points)
    return MeshObject(name=name, vertices=tuple(map(tuple, verts.tolist())),
                      faces=tuple(map(tuple, faces.tolist())), mass=mass, friction=friction,
                      source=source, **kwargs)


def box_scene(size=(0.08, 0.08, 0.06), mass: float = 0.2, friction: float = 0.5, *, name: str = "box",
              position=None, ground_friction: float = 1.0) -> SceneConfig:
    """Flat ground with one box in front of the robot."""
    box = BoxObject(name=name, size=tuple(float(s) for s in size), mass=mass, friction=friction,
                    position=None if position is None else tuple(float(p) for p in position))
    return SceneConfig(name="box", ground_friction=ground_friction, objects=(box,))


def named_scene(name: str) -> SceneConfig:
    """The scene called ``name``: "flat" (ground only) or "box" (one 8 x 8 x 6 cm, 0.2 kg box)."""
    if name == "flat":
        return SceneConfig()
    if name == "box":
        return box_scene()
    raise ValueError(f"unknown scene {name!r}; known scenes: ['flat', 'box'] (or pass a SceneConfig)")
