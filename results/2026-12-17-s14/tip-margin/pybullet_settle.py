"""Probe (session 14): the support polygon margin of the contacts PyBullet settles each held-out object on (0.5 s, robot held), against legsim.resting_tip_margin."""
import numpy as np
import legsim
from legsim.objects import multi_object_set, with_pose, resting_tip_margin
from legsim.scene import SceneConfig
from scipy.spatial import ConvexHull
for o in multi_object_set().test:
    placed = with_pose(o, (1.0, 0.0, o.half_height() + 0.0005))
    sim = legsim.make("pybullet", SceneConfig(name="settle", objects=(placed,)))
    sim.reset(seed=0)
    sim.hold_base()
    for _ in range(500):
        sim.step(np.zeros(12))
    pb, c = sim._pb, sim._client if hasattr(sim, "_client") else None
    body = sim._objects[0]
    kw = {} if c is None else {"physicsClientId": c}
    pts = np.array([p[5][:2] for p in pb.getContactPoints(bodyA=body.uid, bodyB=sim._ground, **kw)])
    com = np.asarray(pb.getBasePositionAndOrientation(body.uid, **kw)[0])[:2]
    m = float(np.min(-ConvexHull(pts - com).equations[:, 2])) if len(pts) >= 3 else float("nan")
    print(o.name, len(pts), "pybullet contact margin", round(100 * m, 2), "resting_tip_margin", round(100 * resting_tip_margin(o), 2))
    sim.close()
