"""Probe (session 14, not shipped): what if each multi-set object rested on the exact hull facet with the largest
real tipping margin (instead of legsim 0.1.x's 0.8-degree face groups)? Re-rests the objects in-process, then runs
tools/push_motion.py with the given arguments on them.

    python results/2026-12-17-s14/rest-rule-probe/probe.py --task multi-push-fixed --method ours --only blob062,blob065
"""
import functools
import sys

import numpy as np

import legmanip.scene
from legsim.objects import resting_tip_margin
from legsim.scene import mesh_object_from_points, polyhedron_inertia

sys.path.insert(0, "tools")
import push_motion  # noqa: E402


def best_facet_rest(obj):
    """``obj`` turned so that it stands on the exact hull facet with the largest tipping margin."""
    from scipy.spatial import ConvexHull

    verts, faces = obj.vertex_array, obj.face_array
    com, _ = polyhedron_inertia(verts, faces, obj.mass)
    best, best_margin = None, -np.inf
    for tri in faces:
        a, b, c = verts[tri]
        n = np.cross(b - a, c - a)
        n /= np.linalg.norm(n)
        on = verts[np.abs((verts - a) @ n) <= 1e-9]
        e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        margin = float(np.min(-ConvexHull(np.stack([(on - com) @ e1, (on - com) @ e2], 1)).equations[:, 2]))
        if margin > best_margin:
            best, best_margin = n, margin
    down = np.array([0.0, 0.0, -1.0])
    axis = np.cross(best, down)
    s, cth = np.linalg.norm(axis), float(best @ down)
    if s < 1e-12:
        rot = np.eye(3) if cth > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        k = axis / s
        kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        rot = np.eye(3) + s * kx + (1 - cth) * kx @ kx
    turned = mesh_object_from_points(verts @ rot.T, name=obj.name, mass=obj.mass, friction=obj.friction,
                                     source=obj.source)
    assert abs(resting_tip_margin(turned) - best_margin) < 1e-6, obj.name
    return turned


original = legmanip.scene._object_set


@functools.lru_cache(maxsize=8)
def re_rested(split, objects_dir):
    return tuple(best_facet_rest(o) for o in original(split, objects_dir))


legmanip.scene._object_set = re_rested
sys.exit(push_motion.main())
