"""Probe (session 14): the tipping margin each multi-set object really rests with, against the one the rest
rule promised, and the best any exact hull facet offers.

legsim's rest rule (objects._rest_on_most_stable_face) groups hull triangles whose normals agree within
0.9999 (0.8 deg) into one "face" and scores the group by the distance from the centre of mass's projection
to the edges of the group's polygon. A rigid body rests on the vertices that lie exactly on its lowest
plane, so the margin it really has is that of the support polygon of the exact facet (vertices within
1e-7 m of the plane). Prints one JSON line per object: promised (group) margin, real margin of the
chosen rest (vertices within 1e-7 m of the lowest point), best real margin over all facets, in cm.
"""
import json

import numpy as np
from scipy.spatial import ConvexHull

from legsim.objects import multi_object_set, multi_test_names


def polygon_margin(flat):
    """Distance from (0, 0) to the nearest edge of the convex hull of ``flat`` (K, 2); < 0 if outside."""
    if len(flat) < 3:
        return -np.inf
    try:
        h = ConvexHull(flat)
    except Exception:
        return -np.inf
    return float(np.min(-h.equations[:, 2]))


def plane_basis(n):
    e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(n, e1)


def facet_margins(verts, faces, tol):
    """Margin of every distinct facet plane: (unit normal, margin) with vertices within ``tol`` m of it."""
    com = np.zeros(3)  # legsim centres hulls on their centre of mass
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    normals = np.cross(b - a, c - a)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    out = []
    for n, p in zip(normals, a, strict=True):
        offset = float(n @ p)
        on = verts[np.abs(verts @ n - offset) < tol]
        e1, e2 = plane_basis(n)
        out.append((n, polygon_margin(np.stack([(on - com) @ e1, (on - com) @ e2], axis=1))))
    return out


def main():
    s = multi_object_set()
    test = set(multi_test_names())
    for o in s.train + s.test:
        v, f = o.vertex_array, o.face_array
        down = np.array([0.0, 0.0, -1.0])
        lowest = v[v[:, 2] < v[:, 2].min() + 1e-7][:, :2]
        real_margin = polygon_margin(lowest)
        group = [m for n, m in facet_margins(v, f, 1e-3) if n @ down > 0.9999]
        best = max(m for _, m in facet_margins(v, f, 1e-7))
        print(json.dumps(dict(name=o.name, split="test" if o.name in test else "train",
                              promised_cm=round(100 * max(group), 2) if group else None,
                              real_cm=round(100 * real_margin, 2), support_vertices=len(lowest),
                              best_facet_cm=round(100 * best, 2))))


if __name__ == "__main__":
    main()
