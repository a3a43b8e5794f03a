"""MuJoCo backend: the generated Go1 MJCF plus the scene, with explicit product-friction contact pairs."""

from __future__ import annotations

import copy
import os

import numpy as np

from .camera import NO_RETURN_LABEL, CameraConfig
from .generate import _fmt, camera_xyaxes, collision_geom_names, mjcf_actuators, mjcf_robot_body
from .robot import GO1, RobotDescription
from .scene import BoxObject, MeshObject, SceneConfig, polyhedron_inertia
from .sim import SimulatorBase

# MuJoCo contact model shared by every pair: soft-constraint time constant and impedance. A 5 ms
# time constant (>= 2 dt at 1 kHz) keeps penetration at ~1 mm under the robot's weight, close to
# Bullet's nearly rigid contacts.
CONTACT_SOLREF = (0.005, 1.0)
CONTACT_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)

# The weld of ``hold_base``: trunk frame to a mocap anchor. The stiffest MuJoCo allows: time constant
# 2 dt (the stable minimum) and impedance 0.9999 (the maximum), so the constraint removes all but
# 1e-4 of the trunk's unconstrained acceleration and the solver's joint accelerations are those of a
# fixed-base robot; the step then snaps away the residual (measured < 1e-9 m, see test_contract).
HOLD_ANCHOR = "base_hold_anchor"
HOLD_WELD = "base_hold"
HOLD_SOLIMP = (0.9999, 0.9999, 0.001, 0.5, 2.0)


def _camera_xml(camera: CameraConfig) -> str:
    return (
        f'<camera name="{camera.name}" pos="{_fmt(camera.position_base)}" '
        f'xyaxes="{_fmt(camera_xyaxes(np.radians(camera.pitch_down_deg)))}" fovy="{camera.vertical_fov_deg:.9g}"/>'
    )


def scene_mjcf(scene: SceneConfig, robot: RobotDescription = GO1, *, dt: float = 0.001,
               cameras: tuple[CameraConfig, ...] = ()) -> str:
    """The full MJCF of ``scene``: ground, objects, the robot with its cameras, contact pairs."""
    robot_geoms = collision_geom_names(robot)
    foot_geoms = {f"{foot}_collision0" for foot in robot.foot_names}
    assets, bodies, env_geoms = [], [], [("ground", scene.ground_friction)]
    for obj in scene.objects:
        geom = f"{obj.name}_geom"
        common = (
            f'name="{geom}" contype="0" conaffinity="0" condim="3" friction="{obj.friction:.9g} 0 0" '
            f'rgba="{_fmt(obj.rgba)}"'
        )
        if isinstance(obj, BoxObject):
            body_inner = f'<geom type="box" size="{_fmt(np.asarray(obj.size) / 2)}" mass="{obj.mass:.9g}" {common}/>'
        elif isinstance(obj, MeshObject):
            verts, faces = obj.vertex_array, obj.face_array
            com, inertia = polyhedron_inertia(verts, faces, obj.mass)
            assets.append(
                f'<mesh name="{obj.name}_mesh" vertex="{_fmt(verts.ravel())}" '
                f'face="{" ".join(str(int(i)) for i in faces.ravel())}"/>'
            )
            full = (inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2])
            body_inner = (
                f'<inertial pos="{_fmt(com)}" mass="{obj.mass:.9g}" fullinertia="{_fmt(full)}"/>'
                f'<geom type="mesh" mesh="{obj.name}_mesh" {common}/>'
            )
        else:
            raise TypeError(f"unsupported scene object {obj!r}")
        bodies.append(f'    <body name="{obj.name}"><freejoint name="{obj.name}_free"/>{body_inner}</body>')
        env_geoms.append((geom, obj.friction))

    # One explicit pair per (robot geom, environment geom) and per environment pair, each with the
    # product friction, so that MuJoCo uses the same coefficient as Bullet (see legsim.scene).
    robot_friction = robot.foot_friction
    pairs = []
    solref, solimp = _fmt(CONTACT_SOLREF), _fmt(CONTACT_SOLIMP)

    def pair(g1, g2, mu):
        pairs.append(
            f'    <pair geom1="{g1}" geom2="{g2}" condim="3" friction="{mu:.9g} {mu:.9g} 0 0 0" '
            f'solref="{solref}" solimp="{solimp}"/>'
        )

    for env, env_mu in env_geoms:
        for rg in robot_geoms:
            # Only feet, calves and the trunk can reach the ground or an object in practice, but
            # all robot geoms are paired so that nothing passes through anything.
            pair(rg, env, robot_friction * env_mu)
    for i, (g1, mu1) in enumerate(env_geoms):
        for g2, mu2 in env_geoms[i + 1:]:
            pair(g1, g2, mu1 * mu2)
    del foot_geoms

    cams = "".join(_camera_xml(c) for c in cameras)
    width = max([c.width for c in cameras] + [1280])
    height = max([c.height for c in cameras] + [960])
    return "\n".join(
        [
            f'<mujoco model="{robot.name}_{scene.name}">',
            '  <compiler angle="radian" autolimits="true"/>',
            f'  <option timestep="{dt:.9g}" gravity="0 0 -9.81" cone="elliptic" impratio="100"/>',
            '  <statistic extent="1" center="0 0 0.3"/>',
            f'  <visual><global offwidth="{width}" offheight="{height}"/>'
            '<map znear="0.02" zfar="4"/><quality shadowsize="0"/></visual>',
            "  <asset>",
            '    <texture name="grid" type="2d" builtin="checker" rgb1="0.55 0.6 0.65" rgb2="0.45 0.5 0.55" '
            'width="256" height="256"/>',
            '    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0"/>',
            '    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.8 0.85 0.9" rgb2="0.4 0.5 0.6" '
            'width="32" height="256"/>',
            *("    " + a for a in assets),
            "  </asset>",
            "  <worldbody>",
            '    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" diffuse="0.8 0.8 0.8"/>',
            '    <geom name="ground" type="plane" size="0 0 0.05" contype="0" conaffinity="0" condim="3" '
            f'friction="{scene.ground_friction:.9g} 0 0" material="grid"/>',
            '    <camera name="overview" mode="targetbody" target="trunk" pos="0.9 -1.1 0.75"/>',
            mjcf_robot_body(robot, contype=0, conaffinity=0, camera_xml=cams),
            *bodies,
            # Last, so that adding it shifts no other body id; no geoms, so it is invisible and collides with nothing.
            f'    <body name="{HOLD_ANCHOR}" mocap="true" pos="{_fmt(scene.robot_base_position)}" '
            f'quat="{_fmt(scene.robot_base_quat)}"/>',
            "  </worldbody>",
            # relpose identity: the trunk frame coincides with the anchor's (MuJoCo's default would be
            # the pose of the reference configuration). Inactive until hold_base.
            "  <equality>",
            f'    <weld name="{HOLD_WELD}" body1="{robot.base_link}" body2="{HOLD_ANCHOR}" relpose="0 0 0 1 0 0 0" '
            f'active="false" solref="{_fmt((2 * dt, 1.0))}" solimp="{_fmt(HOLD_SOLIMP)}"/>',
            "  </equality>",
            "  <contact>",
            *pairs,
            "  </contact>",
            # Net contact forces computed in C each step (world frame, on the second element):
            # the ground on each foot, and the robot on each object.
            "  <sensor>",
            *(f'    <contact name="{foot}_ground_force" geom1="ground" geom2="{foot}_collision0" data="force" '
              'reduce="netforce"/>' for foot in robot.foot_names),
            *(f'    <contact name="{obj.name}_robot_force" subtree1="{robot.base_link}" body2="{obj.name}" '
              'data="force" reduce="netforce"/>' for obj in scene.objects),
            "  </sensor>",
            mjcf_actuators(robot),
            "</mujoco>",
            "",
        ]
    )


def _gl_context(mujoco, width: int, height: int):
    """An off-screen GL context: EGL unless MUJOCO_GL names another platform (headless by default,
    even when mujoco was imported before legsim could set MUJOCO_GL)."""
    if os.environ.get("MUJOCO_GL", "egl").lower() == "egl":
        from mujoco.egl import GLContext

        return GLContext(width, height)
    return mujoco.GLContext(width, height)


_SHARED_GL: dict[int, object] = {}  # process id -> its one GL context (a child process never reuses its parent's)


def _shared_gl_context(mujoco):
    """Returns this process's off-screen GL context, made on first use and kept for the process's life.

    Every renderer draws into its own MjrContext's off-screen framebuffer, so one GL context serves them all;
    making a MjrContext in a context that already made one costs ~110 ms instead of ~500 ms (llvmpipe), and a
    simulator is rebuilt at every episode reset. One context means one rendering thread at a time per process.
    """
    pid = os.getpid()
    if pid not in _SHARED_GL:
        _SHARED_GL[pid] = _gl_context(mujoco, 1280, 960)  # the largest render size; EGL ignores it
    return _SHARED_GL[pid]


class _OffscreenRenderer:
    """Renders one model camera off-screen: RGB, or ID colours and depth read from one pass.

    mujoco.Renderer renders twice for depth plus segmentation; this reads both buffers of one
    segmentation pass (the same public mjv/mjr calls), which halves the cost of a capture.
    """

    def __init__(self, mujoco, model, camera_name: str, width: int, height: int, geom_label: np.ndarray):
        self._mj = mujoco
        self._model = model
        self._geom_label = geom_label
        self._gl = _shared_gl_context(mujoco)
        self._gl.make_current()
        self._ctx = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150.value)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN.value, self._ctx)
        self._ctx.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._scene = mujoco.MjvScene(model, maxgeom=2000)
        self._option = mujoco.MjvOption()
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._camera.fixedcamid = model.camera(camera_name).id
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), dtype=np.uint8)
        self._depth = np.empty((height, width), dtype=np.float32)
        near = np.float32(model.vis.map.znear * model.stat.extent)
        far = np.float32(model.vis.map.zfar * model.stat.extent)
        # Reversed-Z perspective depth -> metric depth (the conversion mujoco.Renderer applies).
        c_coef = -(far + near) / (far - near)
        d_coef = -(np.float32(2) * far * near) / (far - near)
        self._c = float(np.float32(-0.5) * c_coef - np.float32(0.5))
        self._d = float(np.float32(-0.5) * d_coef)

    def _draw(self, data, segment: bool) -> None:
        mj = self._mj
        self._gl.make_current()
        # The GL context is shared: bind this renderer's own off-screen framebuffer before drawing into it.
        mj.mjr_setBuffer(mj.mjtFramebuffer.mjFB_OFFSCREEN.value, self._ctx)
        self._scene.flags[mj.mjtRndFlag.mjRND_SEGMENT] = segment
        self._scene.flags[mj.mjtRndFlag.mjRND_IDCOLOR] = segment
        mj.mjv_updateScene(self._model, data, self._option, None, self._camera, mj.mjtCatBit.mjCAT_ALL.value,
                           self._scene)
        mj.mjr_render(self._rect, self._scene, self._ctx)

    def rgb(self, data) -> np.ndarray:
        """RGB image (H, W, 3) uint8."""
        self._draw(data, segment=False)
        self._mj.mjr_readPixels(self._rgb, None, self._rect, self._ctx)
        return self._rgb[::-1].copy()  # GL rows run bottom-up

    def depth_labels(self, data) -> tuple[np.ndarray, np.ndarray]:
        """(metric depth (H, W) float32, label ids (H, W) int32) from one segmentation pass."""
        mj = self._mj
        self._draw(data, segment=True)
        mj.mjr_readPixels(self._rgb, self._depth, self._rect, self._ctx)
        rgb = self._rgb[::-1].astype(np.int64)
        segid = rgb[..., 0] + (rgb[..., 1] << 8) + (rgb[..., 2] << 16)
        n = self._scene.ngeom
        seg_to_label = np.full(n + 2, NO_RETURN_LABEL, dtype=np.int32)
        geom_type = int(mj.mjtObj.mjOBJ_GEOM)
        for g in self._scene.geoms[:n]:
            if g.segid >= 0 and g.objtype == geom_type:
                seg_to_label[g.segid + 1] = self._geom_label[g.objid]
        labels = seg_to_label[np.minimum(segid, n + 1)]
        depth = (self._d / (self._depth[::-1].astype(np.float64) + self._c)).astype(np.float32)
        return depth, labels

    def close(self) -> None:
        """Free this renderer's GL resources (the process's shared GL context stays)."""
        self._gl.make_current()
        self._ctx.free()


class MujocoSimulator(SimulatorBase):
    """The Go1 and a scene in MuJoCo (elliptic cones, impratio 100, product friction pairs)."""

    backend = "mujoco"

    def __init__(self, scene: SceneConfig, *, dt: float = 0.001, seed: int = 0, robot: RobotDescription = GO1,
                 **kwargs):
        super().__init__(scene, dt=dt, seed=seed, robot=robot, **kwargs)
        import mujoco

        self._mj = mujoco
        self.xml = scene_mjcf(scene, robot, dt=self.dt, cameras=tuple(self._cameras.values()))
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._trunk_body = m.body(robot.base_link).id
        self._hold_weld = m.equality(HOLD_WELD).id
        self._hold_mocap = m.body_mocapid[m.body(HOLD_ANCHOR).id]
        self._joint_qpos = np.array([m.jnt_qposadr[m.joint(j).id] for j in robot.joint_names])
        self._joint_qvel = np.array([m.jnt_dofadr[m.joint(j).id] for j in robot.joint_names])
        if np.array_equal(self._joint_qpos, np.arange(7, 19)) and np.array_equal(self._joint_qvel, np.arange(6, 18)):
            self._read_joints = self._read_joints_contiguous  # slices: no fancy-index gather per read
        self._ground_geom = m.geom("ground").id
        self._geom_leg = np.full(m.ngeom, -1, dtype=np.int64)  # geom id -> leg index of a foot geom
        for i, foot in enumerate(robot.foot_names):
            self._geom_leg[m.geom(f"{foot}_collision0").id] = i
        self._foot_sensor = m.sensor_adr[m.sensor(f"{robot.foot_names[0]}_ground_force").id]
        assert all(m.sensor_adr[m.sensor(f"{f}_ground_force").id] == self._foot_sensor + 3 * i
                   for i, f in enumerate(robot.foot_names))
        self._object_sensor = [m.sensor_adr[m.sensor(f"{o.name}_robot_force").id] for o in scene.objects]
        self._obj_qpos = [m.jnt_qposadr[m.joint(f"{o.name}_free").id] for o in scene.objects]
        self._obj_qvel = [m.jnt_dofadr[m.joint(f"{o.name}_free").id] for o in scene.objects]
        # Segmentation: geom id -> label id (0 ground, 1 robot, 2.. objects).
        robot_bodies = {i for i in range(m.nbody) if self._is_robot_body(i)}
        self._geom_label = np.full(m.ngeom + 1, NO_RETURN_LABEL, dtype=np.int32)
        for g in range(m.ngeom):
            if g == self._ground_geom:
                self._geom_label[g] = 0
            elif m.geom_bodyid[g] in robot_bodies:
                self._geom_label[g] = 1
        for i, obj in enumerate(scene.objects):
            self._geom_label[m.geom(f"{obj.name}_geom").id] = 2 + i
        self._renderers: dict[tuple[str, int, int], _OffscreenRenderer] = {}
        self.reset(seed)

    def __deepcopy__(self, memo: dict) -> MujocoSimulator:
        """Returns an independent copy of this simulator as it is now (mid-episode too): its own model and data, so
        stepping one leaves the other as it was; it makes its own GL renderers on its first capture. Shares only
        the mujoco module."""
        twin = type(self).__new__(type(self))
        memo[id(self)] = twin
        for key, value in vars(self).items():
            if key == "_mj":
                twin._mj = value
            elif key == "_renderers":  # GL resources bound to this model; never shared
                twin._renderers = {}
            else:
                setattr(twin, key, copy.deepcopy(value, memo))
        return twin

    def _is_robot_body(self, body: int) -> bool:
        while body > 0:
            if body == self._trunk_body:
                return True
            body = self.model.body_parentid[body]
        return False

    # ------------------------------------------------------------------ primitives
    def _after_reset(self) -> None:
        self._mj.mj_resetData(self.model, self.data)

    def _sync(self) -> None:
        self._mj.mj_forward(self.model, self.data)

    def _engage_hold(self, pos, quat) -> None:
        d = self.data
        d.mocap_pos[self._hold_mocap] = pos
        d.mocap_quat[self._hold_mocap] = quat
        d.eq_active[self._hold_weld] = 1

    def _disengage_hold(self) -> None:
        self.data.eq_active[self._hold_weld] = 0

    def _physics_step(self, torques, push_force) -> None:
        d = self.data
        d.ctrl[:] = torques
        if push_force is not None:
            d.xfrc_applied[self._trunk_body, :3] = push_force
        self._mj.mj_step(self.model, d)
        if push_force is not None:
            d.xfrc_applied[self._trunk_body, :3] = 0.0

    def _read_base(self):
        d = self.data
        quat = d.qpos[3:7].copy()
        rot = np.empty(9)
        self._mj.mju_quat2Mat(rot, quat)
        return d.qpos[0:3].copy(), quat, rot.reshape(3, 3), d.qvel[0:3].copy(), d.qvel[3:6].copy()

    def _base_lin_vel(self):
        return self.data.qvel[0:3].copy()

    def _read_joints(self):
        return self.data.qpos[self._joint_qpos].copy(), self.data.qvel[self._joint_qvel].copy()

    def _read_joints_contiguous(self):
        # The generated model lists the joints in JOINT_NAMES order right after the free joint.
        return self.data.qpos[7:19].copy(), self.data.qvel[6:18].copy()

    def _read_foot_forces(self) -> np.ndarray:
        return self.data.sensordata[self._foot_sensor:self._foot_sensor + 12].reshape(4, 3).copy()

    def _read_robot_object_force(self, index: int) -> np.ndarray:
        adr = self._object_sensor[index]
        return self.data.sensordata[adr:adr + 3].copy()

    def _read_foot_touching(self) -> np.ndarray:
        touching = np.zeros(4, dtype=bool)
        d = self.data
        for c in range(d.ncon):
            g1, g2 = d.contact.geom[c]
            if g1 == self._ground_geom and self._geom_leg[g2] >= 0:
                touching[self._geom_leg[g2]] |= d.contact.dist[c] <= 1e-3
            elif g2 == self._ground_geom and self._geom_leg[g1] >= 0:
                touching[self._geom_leg[g1]] |= d.contact.dist[c] <= 1e-3
        return touching

    def _write_base(self, pos, quat, lin_vel, ang_vel_base) -> None:
        d = self.data
        d.qpos[0:3] = pos
        d.qpos[3:7] = quat
        d.qvel[0:3] = lin_vel
        d.qvel[3:6] = ang_vel_base

    def _write_joints(self, q, dq) -> None:
        self.data.qpos[self._joint_qpos] = q
        self.data.qvel[self._joint_qvel] = dq

    def _read_object(self, index):
        a = self._obj_qpos[index]
        return self.data.qpos[a:a + 3].copy(), self.data.qpos[a + 3:a + 7].copy()

    def _read_object_velocity(self, index):
        from .robot import quat_to_matrix

        a, v = self._obj_qpos[index], self._obj_qvel[index]
        rot = quat_to_matrix(self.data.qpos[a + 3:a + 7])
        return self.data.qvel[v:v + 3].copy(), rot @ self.data.qvel[v + 3:v + 6]

    def _write_object(self, index, pos, quat) -> None:
        a, v = self._obj_qpos[index], self._obj_qvel[index]
        self.data.qpos[a:a + 3] = pos
        self.data.qpos[a + 3:a + 7] = quat
        self.data.qvel[v:v + 6] = 0.0

    # ------------------------------------------------------------------ rendering
    def _renderer(self, camera: str, width: int, height: int) -> _OffscreenRenderer:
        key = (camera, width, height)
        if key not in self._renderers:
            self._renderers[key] = _OffscreenRenderer(self._mj, self.model, camera, width, height, self._geom_label)
        return self._renderers[key]

    def _update_kinematics(self) -> None:
        # mj_step leaves body poses one step behind qpos; cameras need the current ones.
        self._mj.mj_kinematics(self.model, self.data)
        self._mj.mj_camlight(self.model, self.data)

    def _render_depth_labels(self, camera: CameraConfig):
        self._update_kinematics()
        renderer = self._renderer(camera.name, camera.width, camera.height)
        depth, labels = renderer.depth_labels(self.data)
        depth[(labels == NO_RETURN_LABEL) | (depth >= camera.far)] = 0.0
        labels[depth == 0] = NO_RETURN_LABEL
        return depth, labels

    def render(self, width: int = 640, height: int = 480, camera: str = "overview") -> np.ndarray:
        """RGB image (height, width, 3) uint8 from the overview camera (or a named camera)."""
        if camera != "overview" and camera not in self._cameras:
            raise KeyError(f"unknown camera {camera!r}; cameras are {['overview', *self._cameras]}")
        self._update_kinematics()
        width, height = int(width), int(height)
        if not (0 < width <= 1280 and 0 < height <= 960):
            raise ValueError(f"render size must be within 1280 x 960, got {width} x {height}")
        return self._renderer(camera, width, height).rgb(self.data)

    def close(self) -> None:
        """Free the GL renderers."""
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()
