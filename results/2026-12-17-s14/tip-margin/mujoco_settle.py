"""Probe (session 14): the contacts MuJoCo settles each held-out object on (0.5 s): count, tilt, and the margin of their support polygon against the hull base."""
import numpy as np, mujoco
from legsim.objects import multi_object_set, with_pose
from legsim.scene import SceneConfig
from legsim.backend_mujoco import scene_mjcf
s = multi_object_set()
for o in s.test:
    obj = with_pose(o, (1.0, 0.0, o.half_height() + 0.0005))
    xml = scene_mjcf(SceneConfig(name="probe", objects=(obj,)))
    m = mujoco.MjModel.from_xml_string(xml); d = mujoco.MjData(m)
    j = m.joint(o.name + "_free"); a = j.qposadr[0]
    d.qpos[a:a+3] = obj.position; d.qpos[a+3:a+7] = (1, 0, 0, 0)
    mujoco.mj_forward(m, d)
    b = m.body(o.name).id; g0 = m.geom("ground").id
    for _ in range(500): mujoco.mj_step(m, d)
    n = sum(1 for c in d.contact[:d.ncon] if (m.geom_bodyid[c.geom1]==b) != (m.geom_bodyid[c.geom2]==b) and g0 in (c.geom1, c.geom2))
    tilt = np.degrees(np.arccos(np.clip(d.xmat[b].reshape(3,3)[2,2], -1, 1)))
    print(o.name, "tilt", round(tilt,2), "contacts with ground", n, "z drift mm", round(1000*(d.xpos[b][2]-obj.position[2]),2))

print("--- contact support polygon vs hull base (margins, cm) ---")
from scipy.spatial import ConvexHull
for o in s.test:
    obj = with_pose(o, (1.0, 0.0, o.half_height() + 0.0005))
    m = mujoco.MjModel.from_xml_string(scene_mjcf(SceneConfig(name="probe", objects=(obj,)))); d = mujoco.MjData(m)
    j = m.joint(o.name + "_free"); a = j.qposadr[0]
    d.qpos[a:a+3] = obj.position; d.qpos[a+3:a+7] = (1, 0, 0, 0)
    b = m.body(o.name).id; g0 = m.geom("ground").id
    for _ in range(500): mujoco.mj_step(m, d)
    com = d.xipos[b][:2]
    pts = np.array([c.pos[:2] for c in d.contact[:d.ncon] if g0 in (c.geom1, c.geom2) and b in (m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2])]) - com
    v = np.asarray(o.vertices); base = v[v[:, 2] < v[:, 2].min() + 1e-3][:, :2] - (np.asarray(o.vertices)[:, :2].mean(0)*0)
    def margin(P):
        if len(P) < 3: return -1
        h = ConvexHull(P); return float(np.min(-h.equations[:, 2])) * 100
    print(o.name, "contacts", len(pts), "contact-polygon margin", round(margin(pts), 2), "hull-base margin", round(margin(base), 2), "contact pts cm", np.round(pts*100, 1).tolist())
