"""Probe: how stable each object of legsim's multi set rests, as the set builds it (its hull on the face with the
largest tipping margin). Per object: height (cm), the resting face's tipping margin d (cm: the least distance from
the centre of mass's projection to the face's edges), the centre of mass's height h over the floor (cm), the
tipping angle atan(d/h) (deg), and the highest level push that slides it rather than tips it, d / mu (cm, mu = 0.5,
the floor friction; quasi-static, the push through the centre of mass's vertical plane toward the nearest edge).

    python results/2026-12-19-s21/probe/stability.py
"""
import json

import numpy as np
from scipy.spatial import ConvexHull

import legsim

for split in ("train", "test"):
    for obj in legsim.objects.object_set("multi", split):
        verts = np.asarray(obj.vertices, dtype=np.float64)
        hull = ConvexHull(verts)
        com = verts.mean(axis=0)  # refined below: the hull's volume centroid
        tets = [(verts[s[0]], verts[s[1]], verts[s[2]]) for s in hull.simplices]
        origin = verts.mean(axis=0)
        vols = np.array([abs(np.dot(a - origin, np.cross(b - origin, c - origin))) / 6 for a, b, c in tets])
        cents = np.array([(a + b + c + origin) / 4 for a, b, c in tets])
        com = (vols[:, None] * cents).sum(0) / vols.sum()
        floor = verts[:, 2].min()
        base = verts[verts[:, 2] < floor + 2e-3][:, :2]  # the resting face (within 2 mm of the floor)
        polygon = ConvexHull(base) if len(base) >= 3 else None
        margin = float(np.min(-(polygon.equations[:, :2] @ com[:2] + polygon.equations[:, 2]))) if polygon else 0.0
        h = com[2] - floor
        print(json.dumps({"object": obj.name, "split": split, "height_cm": round(100 * float(np.ptp(verts[:, 2])), 1),
                          "margin_cm": round(100 * margin, 2), "com_height_cm": round(100 * h, 2),
                          "tip_angle_deg": round(float(np.degrees(np.arctan2(margin, h))), 1),
                          "max_sliding_push_cm": round(100 * margin / 0.5, 2)}))
