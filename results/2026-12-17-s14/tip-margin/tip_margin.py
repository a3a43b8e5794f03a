"""Static tipping margin of every multi-set object on its resting face (session-14 probe).

For a convex object resting on the ground and pushed horizontally at contact height h by a force that is
just enough to slide it (ground friction mu), it tips about its leading support edge before sliding when
    mu * (h_com ... ) -- quasi-static: F * h > m g d   with F = mu m g   =>   h > d / mu
where d is the horizontal distance from the centre of mass to the support polygon's edge in the push
direction. The smallest d over directions (the margin) bounds the lowest push that can tip it.
Prints, per object: split, extents, mass, COM height, support-polygon area, margin d_min, median d over
16 directions, and h_tip = d / mu for mu = ground * object friction.
"""
import json
import sys

import numpy as np
from scipy.spatial import ConvexHull

from legsim.objects import multi_object_set

def support_distances(verts, n_dirs=16, tol=3e-3):
    z0 = verts[:, 2].min()
    base = verts[verts[:, 2] < z0 + tol][:, :2]
    com = np.zeros(2)  # vertices are centred on the centre of mass
    dists = []
    for a in np.linspace(0, 2 * np.pi, n_dirs, endpoint=False):
        u = np.array([np.cos(a), np.sin(a)])
        dists.append(float((base @ u).max() - com @ u) if len(base) else 0.0)
    area = ConvexHull(base).volume if len(base) >= 3 else 0.0
    return np.array(dists), area, -z0

def main(mu_ground):
    s = multi_object_set()
    rows = []
    for split, objs in (("train", s.train), ("test", s.test)):
        for o in objs:
            v = np.asarray(o.vertices)
            d, area, hcom = support_distances(v)
            mu = mu_ground * o.friction
            ext = v.max(0) - v.min(0)
            rows.append(dict(name=o.name, split=split, extent_cm=[round(float(e) * 100, 1) for e in ext],
                             mass_kg=round(float(o.mass), 3), com_height_cm=round(hcom * 100, 2),
                             base_area_cm2=round(area * 1e4, 2), margin_min_cm=round(d.min() * 100, 2),
                             margin_median_cm=round(float(np.median(d)) * 100, 2),
                             tip_height_min_cm=round(d.min() / mu * 100, 2), mu=mu))
    rows.sort(key=lambda r: r["margin_min_cm"])
    for r in rows:
        print(json.dumps(r))

if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1.0)
