"""Cross-simulator checks: the same experiment in MuJoCo and PyBullet must give nearly the same number."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .factory import make
from .objects import object_set, with_pose
from .robot import GO1
from .scene import BoxObject, SceneConfig, box_scene
from .sim import SimulatorBase, pose_matrix

STAND_KP, STAND_KD = 80.0, 2.0  # joint PD gains of the stand and of the proxy push, N m/rad, N m s/rad


@dataclass(frozen=True, kw_only=True)
class Check:
    """One quantity measured in both backends."""

    name: str
    mujoco: float
    pybullet: float
    tolerance: float
    note: str
    # The disagreement; None: |mujoco - pybullet|. Cloud checks compare the clouds themselves.
    difference: float | None = None

    @property
    def diff(self) -> float:
        """The disagreement between the backends (|mujoco - pybullet| unless given)."""
        return abs(self.mujoco - self.pybullet) if self.difference is None else float(self.difference)

    @property
    def passed(self) -> bool:
        """Whether the two backends agree within the tolerance."""
        return bool(np.isfinite(self.diff) and self.diff <= self.tolerance)

    def as_dict(self) -> dict:
        """JSON-ready record {name, mujoco, pybullet, diff, tolerance, pass, note}."""
        return {"name": self.name, "mujoco": self.mujoco, "pybullet": self.pybullet, "diff": self.diff,
                "tolerance": self.tolerance, "pass": self.passed, "note": self.note}


def _pd(sim: SimulatorBase, q_des: np.ndarray) -> np.ndarray:
    s = sim.state()
    return STAND_KP * (q_des - s.q) - STAND_KD * s.dq


def stand_height(backend: str, seconds: float = 2.0) -> float:
    """Trunk height (m) after a joint-PD stand at q = (0, 0.9, -1.8), mean of the last 0.2 s."""
    sim = make(backend, "flat")
    q_des = GO1.standing_q
    heights = []
    steps = int(round(seconds / sim.dt))
    for i in range(steps):
        sim.step(_pd(sim, q_des))
        if i >= steps - int(round(0.2 / sim.dt)):
            heights.append(sim.state().base_pos[2])
    sim.close()
    return float(np.mean(heights))


def box_rest_height(backend: str) -> float:
    """Height (m) of an 8 x 8 x 6 cm box dropped from 5 cm (tilted 10 deg) after 1 s."""
    angle = np.radians(10.0)
    box = BoxObject(name="box", position=(0.6, 0.0, 0.08), quat=(np.cos(angle / 2), np.sin(angle / 2), 0.0, 0.0))
    sim = make(backend, SceneConfig(name="drop", objects=(box,)))
    sim.hold_base()  # keep the robot out of the way, standing still
    for _ in range(1000):
        sim.step(np.zeros(12))
    z = float(sim.object_pose("box")[2, 3])
    sim.close()
    return z


def _chamfer(a: np.ndarray, b: np.ndarray) -> float:
    from scipy.spatial import cKDTree

    return float(0.5 * (cKDTree(b).query(a)[0].mean() + cKDTree(a).query(b)[0].mean()))


def camera_scene() -> SceneConfig:
    """A box and two multi-set objects in front of the head camera."""
    train = {o.name: o for o in object_set("multi", "train")}
    bottle, blob = train["bottle"], train["blob004"]
    return SceneConfig(
        name="camera_check",
        objects=(
            BoxObject(name="box", position=(0.45, 0.0, 0.03)),
            with_pose(bottle, (0.42, 0.15, bottle.half_height())),
            with_pose(blob, (0.50, -0.16, blob.half_height())),
        ),
    )


def camera_clouds(backend: str) -> tuple[dict[str, np.ndarray], dict[str, float]]:
    """Object point clouds (base frame) of :func:`camera_scene` at the initial stance, and each cloud's
    mean distance to the object's true surface (m)."""
    scene = camera_scene()
    sim = make(backend, scene)
    frame = sim.capture("head")
    T_world_base = pose_matrix(sim.state().base_pos, sim.state().base_quat)
    clouds, accuracy = {}, {}
    for obj in scene.objects:
        cloud = frame.points_of(obj.name)
        T_obj_base = np.linalg.inv(sim.object_pose(obj.name)) @ T_world_base
        local = cloud @ T_obj_base[:3, :3].T + T_obj_base[:3, 3]
        clouds[obj.name] = cloud
        accuracy[obj.name] = float(_surface_distance(obj, local).mean())
    sim.close()
    return clouds, accuracy


def _surface_distance(obj, local_points: np.ndarray) -> np.ndarray:
    """Distance (N,) of object-frame points to the object's surface (boxes exact, hulls by faces)."""
    if isinstance(obj, BoxObject):
        half = np.asarray(obj.size) / 2
        q = np.abs(local_points) - half
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        inside = np.minimum(np.max(q, axis=1), 0.0)
        return np.abs(outside + inside)
    # Convex hull: signed distance = max over face planes (exact inside, lower bound outside).
    verts, faces = obj.vertex_array, obj.face_array
    a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    normals = np.cross(b - a, c - a)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    offsets = np.einsum("ij,ij->i", normals, a)
    return np.abs(np.max(local_points @ normals.T - offsets, axis=1))


PUSH_LEG = "FL"


def proxy_push_scene() -> SceneConfig:
    """A box just ahead of the FL foot for the held-trunk push."""
    foot = GO1.foot_position_leg(PUSH_LEG, GO1.standing_leg_q)
    return box_scene(position=(foot[0] + 0.10, foot[1], 0.03), friction=0.5)


def push_foot_path(t: float) -> np.ndarray:
    """FL foot target (3,) in the trunk frame at time ``t`` s of the scripted push."""
    stand = GO1.foot_position_leg(PUSH_LEG, GO1.standing_leg_q)
    lifted = stand + np.array([-0.02, 0.0, 0.045])  # back and up: clear of the ground
    low = stand + np.array([-0.02, 0.0, 0.012])  # at the box's mid height (foot radius 2.3 cm)
    end = low + np.array([0.18, 0.0, 0.0])
    keys = [(0.0, stand), (0.3, lifted), (0.5, low), (1.3, end), (1.6, end), (1.9, lifted)]
    for (t0, p0), (t1, p1) in zip(keys, keys[1:], strict=False):
        if t <= t1:
            a = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
            a = a * a * (3 - 2 * a)  # smoothstep
            return p0 + a * (p1 - p0)
    return keys[-1][1]


def proxy_push_displacement(backend: str, seconds: float = 2.5) -> float:
    """Box x displacement (m) when the held-trunk robot pushes it with its FL foot under joint PD."""
    sim = make(backend, proxy_push_scene())
    start = sim.object_pose("box")[0, 3]
    sim.hold_base(pose_matrix(sim.scene.robot_base_position, sim.scene.robot_base_quat))
    leg = GO1.leg_names.index(PUSH_LEG)
    q_des = GO1.standing_q.copy()
    for i in range(int(round(seconds / sim.dt))):
        q_des[3 * leg:3 * leg + 3] = GO1.leg_ik(PUSH_LEG, push_foot_path(i * sim.dt))
        sim.step(_pd(sim, q_des))
    dx = float(sim.object_pose("box")[0, 3] - start)
    sim.close()
    return dx


def run_crosscheck() -> dict:
    """All checks; JSON-ready {"checks": [...], "pass": bool}."""
    stand = {b: stand_height(b) for b in ("mujoco", "pybullet")}
    rest = {b: box_rest_height(b) for b in ("mujoco", "pybullet")}
    captured = {b: camera_clouds(b) for b in ("mujoco", "pybullet")}
    clouds = {b: captured[b][0] for b in captured}
    accuracy = {b: max(captured[b][1].values()) for b in captured}
    chamfers = {name: _chamfer(clouds["mujoco"][name], clouds["pybullet"][name]) for name in clouds["mujoco"]}
    push = {b: proxy_push_displacement(b) for b in ("mujoco", "pybullet")}
    counts = {b: {n: len(c) for n, c in clouds[b].items()} for b in clouds}
    checks = [
        Check(name="stand_height_m", mujoco=stand["mujoco"], pybullet=stand["pybullet"], tolerance=0.01,
              note=f"joint PD (kp {STAND_KP}, kd {STAND_KD}) at q=(0, 0.9, -1.8) for 2 s; trunk z, mean of last 0.2 s"),
        Check(name="box_rest_z_m", mujoco=rest["mujoco"], pybullet=rest["pybullet"], tolerance=0.001,
              note="8x8x6 cm box dropped tilted from 5 cm; centre z after 1 s (ideal 0.03); 1 mm = under one "
                   "depth pixel at 0.45 m"),
        Check(name="camera_chamfer_m", mujoco=accuracy["mujoco"], pybullet=accuracy["pybullet"],
              difference=max(chamfers.values()), tolerance=0.005,
              note=f"head camera 320x240, box + bottle + blob004 at the initial stance; diff = worst symmetric "
                   f"mean chamfer between the two backends' clouds of one object "
                   f"{ {k: round(v, 5) for k, v in chamfers.items()} }; mujoco/pybullet = worst mean distance "
                   f"of a backend's object cloud to the true object surface; points {counts}"),
        Check(name="proxy_push_dx_m", mujoco=push["mujoco"], pybullet=push["pybullet"], tolerance=0.01,
              note="trunk held at the standing pose, FL foot under joint PD along one scripted push of 18 cm "
                   "into an 8x8x6 cm 0.2 kg box (friction 0.5x1.0 ground, 0.5x0.8 foot); tolerance 1 cm = one third "
                   "of the 3 cm success threshold on mean flow, so both simulators agree on task success"),
    ]
    return {"checks": [c.as_dict() for c in checks], "pass": all(c.passed for c in checks)}
