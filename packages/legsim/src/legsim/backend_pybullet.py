"""PyBullet backend: the generated Go1 URDF plus the scene, torque control at 1 kHz.

PyBullet reports a body's base pose and velocity at its centre of mass (inertial frame); this
adapter converts to the trunk frame and to (w, x, y, z) quaternions so that the public API matches
the MuJoCo backend exactly.
"""

from __future__ import annotations

import numpy as np

from .camera import NO_RETURN_LABEL, CameraConfig, plane_depth
from .generate import urdf_path
from .robot import GO1, RobotDescription, matrix_to_quat, quat_to_matrix
from .scene import BoxObject, MeshObject, SceneConfig, polyhedron_inertia
from .sim import SimulatorBase

SOLVER_ITERATIONS = 50
"""Bullet's sequential-impulse iterations per step; enough for the 4-foot stance to converge."""

HOLD_MAX_FORCE = 1e5
"""N: the fixed constraint of ``hold_base`` may push as hard as it needs (the robot weighs 125 N)."""


def _xyzw(quat_wxyz) -> list[float]:
    w, x, y, z = quat_wxyz
    return [float(x), float(y), float(z), float(w)]


def _wxyz(quat_xyzw) -> np.ndarray:
    x, y, z, w = quat_xyzw
    return np.array([w, x, y, z], dtype=np.float64)


def _cross(a, b) -> np.ndarray:
    # np.cross costs ~10 us on 3-vectors; this is the hot path of every state read.
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


class _Body:
    """A PyBullet body id plus the fixed transform between its link frame and its COM frame."""

    def __init__(self, pb, client: int, uid: int):
        info = pb.getDynamicsInfo(uid, -1, physicsClientId=client)
        self.uid = uid
        self.com_pos = tuple(info[3])  # COM frame in the link frame (position, quat x y z w)
        self.com_orn = tuple(info[4])
        self.inv_pos, self.inv_orn = pb.invertTransform(self.com_pos, self.com_orn)


class PybulletSimulator(SimulatorBase):
    """The Go1 and a scene in PyBullet (DIRECT, product friction, no self-collision)."""

    backend = "pybullet"

    def __init__(self, scene: SceneConfig, *, dt: float = 0.001, seed: int = 0, robot: RobotDescription = GO1,
                 **kwargs):
        super().__init__(scene, dt=dt, seed=seed, robot=robot, **kwargs)
        if robot is not GO1:
            raise ValueError("the PyBullet backend loads the shipped Go1 URDF; custom robots need a URDF")
        import pybullet as pb

        self._pb = pb
        self._client = pb.connect(pb.DIRECT)
        self.reset(seed)  # builds the world

    def __deepcopy__(self, memo: dict):
        raise TypeError("a PybulletSimulator cannot be copied: its state lives in a PyBullet physics server; "
                        "copy a MujocoSimulator instead")

    def _build_world(self) -> None:
        """Create ground, robot and objects in a fresh Bullet world (same order, same ids)."""
        pb, c, scene, robot = self._pb, self._client, self.scene, self.robot
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=self.dt, numSubSteps=0, numSolverIterations=SOLVER_ITERATIONS,
                                     deterministicOverlappingPairs=1, physicsClientId=c)
        # Ground: an infinite collision plane; the camera takes its depth from the analytic plane
        # (exact, and free of rasterisation error on huge triangles).
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        # A body without a visual shape is drawn from its collision shape; a tiny visual far below
        # the ground keeps TinyRenderer from rasterising the plane (a third of a capture's cost).
        hidden = pb.createVisualShape(pb.GEOM_SPHERE, radius=1e-4, visualFramePosition=[0, 0, -100],
                                      physicsClientId=c)
        self._ground = pb.createMultiBody(0.0, plane, hidden, [0, 0, 0], [0, 0, 0, 1], physicsClientId=c)
        pb.changeDynamics(self._ground, -1, lateralFriction=scene.ground_friction, restitution=0.0,
                          rollingFriction=0.0, spinningFriction=0.0, physicsClientId=c)
        uid = pb.loadURDF(str(urdf_path()), [0, 0, 0.5], flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
        self._robot = _Body(pb, c, uid)
        names = {pb.getJointInfo(uid, j, physicsClientId=c)[1].decode(): j
                 for j in range(pb.getNumJoints(uid, physicsClientId=c))}
        link_names = {pb.getJointInfo(uid, j, physicsClientId=c)[12].decode(): j
                      for j in range(pb.getNumJoints(uid, physicsClientId=c))}
        self._joints = [names[j] for j in robot.joint_names]
        self._foot_links = {link_names[f]: i for i, f in enumerate(robot.foot_names)}
        for link in range(-1, pb.getNumJoints(uid, physicsClientId=c)):
            pb.changeDynamics(uid, link, lateralFriction=robot.foot_friction, restitution=0.0, rollingFriction=0.0,
                              spinningFriction=0.0, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                              activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c)
        # The URDF carries no materials (legctl keeps a byte-identical copy); colour it like MuJoCo's.
        for link in range(-1, pb.getNumJoints(uid, physicsClientId=c)):
            pb.changeVisualShape(uid, link, rgbaColor=[0.25, 0.25, 0.3, 1.0], physicsClientId=c)
        # Bullet's default velocity motors would hold the joints; switch them off for torque control.
        pb.setJointMotorControlArray(uid, self._joints, pb.VELOCITY_CONTROL, forces=[0.0] * 12, physicsClientId=c)
        self._objects: list[_Body] = []
        for obj in scene.objects:
            self._objects.append(self._create_object(obj))
        self._hold_constraint: int | None = None  # resetSimulation removed any earlier one
        self._uid_label = {self._ground: 0, uid: 1}
        self._uid_label.update({body.uid: 2 + i for i, body in enumerate(self._objects)})

    def _create_object(self, obj) -> _Body:
        pb, c = self._pb, self._client
        rgba = list(obj.rgba)
        if isinstance(obj, BoxObject):
            half = [s / 2.0 for s in obj.size]
            col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=c)
            vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=c)
            uid = pb.createMultiBody(obj.mass, col, vis, [0, 0, 1], [0, 0, 0, 1], physicsClientId=c)
        elif isinstance(obj, MeshObject):
            verts, faces = obj.vertex_array, obj.face_array
            col = pb.createCollisionShape(pb.GEOM_MESH, vertices=verts.tolist(), physicsClientId=c)
            vis = pb.createVisualShape(pb.GEOM_MESH, vertices=verts.tolist(), indices=faces.ravel().tolist(),
                                       rgbaColor=rgba, physicsClientId=c)
            # Bullet would approximate a hull's inertia by its bounding box; give it the exact
            # polyhedron inertia that MuJoCo gets too, in principal axes.
            com, inertia = polyhedron_inertia(verts, faces, obj.mass)
            moments, axes = np.linalg.eigh(inertia)
            if np.linalg.det(axes) < 0:
                axes[:, 0] = -axes[:, 0]
            uid = pb.createMultiBody(obj.mass, col, vis, [0, 0, 1], [0, 0, 0, 1],
                                     baseInertialFramePosition=com.tolist(),
                                     baseInertialFrameOrientation=_xyzw(matrix_to_quat(axes)), physicsClientId=c)
            # Bullet pads convex hulls by a collision margin (objects would float ~1 mm); MuJoCo has none.
            pb.changeDynamics(uid, -1, localInertiaDiagonal=moments.tolist(), collisionMargin=0.0,
                              physicsClientId=c)
        else:
            raise TypeError(f"unsupported scene object {obj!r}")
        # No sleeping: MuJoCo never freezes bodies, and Bullet's sleep timers survive restoreState,
        # which would make a reset run differ from a fresh one.
        pb.changeDynamics(uid, -1, lateralFriction=obj.friction, restitution=0.0, rollingFriction=0.0,
                          spinningFriction=0.0, linearDamping=0.0, angularDamping=0.0,
                          activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING, physicsClientId=c)
        return _Body(pb, c, uid)

    # ------------------------------------------------------------------ frame conversions
    def _read_body(self, body: _Body):
        """(link position, quat x y z w, rotation (3, 3), link-origin velocity, angular velocity), world."""
        pb, c = self._pb, self._client
        p_com, q_com = pb.getBasePositionAndOrientation(body.uid, physicsClientId=c)
        v_com, w_world = pb.getBaseVelocity(body.uid, physicsClientId=c)
        p_link, q_link = pb.multiplyTransforms(p_com, q_com, body.inv_pos, body.inv_orn, physicsClientId=c)
        rot = np.array(pb.getMatrixFromQuaternion(q_link, physicsClientId=c)).reshape(3, 3)
        p_link = np.array(p_link)
        w_world = np.array(w_world)
        v_link = np.array(v_com) + _cross(w_world, p_link - np.array(p_com))
        return p_link, q_link, rot, v_link, w_world

    def _write_body(self, body: _Body, pos, quat_wxyz, lin_vel, ang_vel_world) -> None:
        pb, c = self._pb, self._client
        p_com, q_com = pb.multiplyTransforms(list(pos), _xyzw(quat_wxyz), body.com_pos, body.com_orn,
                                             physicsClientId=c)
        pb.resetBasePositionAndOrientation(body.uid, p_com, q_com, physicsClientId=c)
        v_com = np.asarray(lin_vel, dtype=float) + _cross(ang_vel_world, np.subtract(p_com, pos))
        pb.resetBaseVelocity(body.uid, v_com.tolist(), list(ang_vel_world), physicsClientId=c)

    # ------------------------------------------------------------------ primitives
    def _after_reset(self) -> None:
        # A rebuilt world: restoreState leaves contact caches of free bodies behind (a reset run
        # then drifts ~1e-6 m from a fresh one); rebuilding repeats a fresh run bit for bit.
        self._build_world()

    def _engage_hold(self, pos, quat) -> None:
        pb, c, body = self._pb, self._client, self._robot
        self._disengage_hold()
        # The base's constraint frame is its COM frame: weld that frame to where it sits at the held pose.
        p_com, q_com = pb.multiplyTransforms(list(pos), _xyzw(quat), body.com_pos, body.com_orn, physicsClientId=c)
        self._hold_constraint = pb.createConstraint(
            body.uid, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], list(p_com),
            childFrameOrientation=list(q_com), physicsClientId=c)
        pb.changeConstraint(self._hold_constraint, maxForce=HOLD_MAX_FORCE, physicsClientId=c)

    def _disengage_hold(self) -> None:
        if self._hold_constraint is not None:
            self._pb.removeConstraint(self._hold_constraint, physicsClientId=self._client)
            self._hold_constraint = None

    def _physics_step(self, torques, push_force) -> None:
        pb, c, uid = self._pb, self._client, self._robot.uid
        clipped = np.minimum(np.maximum(torques, self._neg_torque_limits), self._torque_limits)
        pb.setJointMotorControlArray(uid, self._joints, pb.TORQUE_CONTROL, forces=clipped, physicsClientId=c)
        if push_force is not None:
            p_com, _ = pb.getBasePositionAndOrientation(uid, physicsClientId=c)
            pb.applyExternalForce(uid, -1, list(push_force), p_com, pb.WORLD_FRAME, physicsClientId=c)
        pb.stepSimulation(physicsClientId=c)

    def _base_lin_vel(self) -> np.ndarray:
        return self._read_body(self._robot)[3]

    def _read_base(self):
        p, q, r, v, w = self._read_body(self._robot)
        return p, _wxyz(q), r, v, r.T @ w

    def _read_joints(self):
        states = self._pb.getJointStates(self._robot.uid, self._joints, physicsClientId=self._client)
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    def _read_foot_forces(self) -> np.ndarray:
        forces = np.zeros((4, 3))
        contacts = self._pb.getContactPoints(bodyA=self._robot.uid, bodyB=self._ground, physicsClientId=self._client)
        for con in contacts:
            leg = self._foot_links.get(con[3])
            if leg is None:
                continue
            # Force of B (ground) on A (foot): normal along contactNormalOnB, plus the two friction
            # components along their reported directions.
            forces[leg] += (con[9] * np.asarray(con[7]) + con[10] * np.asarray(con[11])
                            + con[12] * np.asarray(con[13]))
        return forces

    def _read_robot_object_force(self, index: int) -> np.ndarray:
        force = np.zeros(3)
        # Query with the robot as body A and negate: with the object as A, Bullet flips the normal but
        # not the friction directions (checked against the box's momentum balance).
        contacts = self._pb.getContactPoints(bodyA=self._robot.uid, bodyB=self._objects[index].uid,
                                             physicsClientId=self._client)
        for con in contacts:
            force -= con[9] * np.asarray(con[7]) + con[10] * np.asarray(con[11]) + con[12] * np.asarray(con[13])
        return force

    def _read_foot_touching(self) -> np.ndarray:
        touching = np.zeros(4, dtype=bool)
        for link, leg in self._foot_links.items():
            close = self._pb.getClosestPoints(self._robot.uid, self._ground, 1e-3, linkIndexA=link,
                                              physicsClientId=self._client)
            touching[leg] = len(close) > 0
        return touching

    def _write_base(self, pos, quat, lin_vel, ang_vel_base) -> None:
        ang_world = quat_to_matrix(quat) @ np.asarray(ang_vel_base, dtype=float)
        self._write_body(self._robot, pos, quat, lin_vel, ang_world)

    def _write_joints(self, q, dq) -> None:
        for j, qi, dqi in zip(self._joints, q, dq, strict=True):
            self._pb.resetJointState(self._robot.uid, j, float(qi), float(dqi), physicsClientId=self._client)

    def _read_object(self, index):
        p, q, _, _, _ = self._read_body(self._objects[index])
        return p, _wxyz(q)

    def _read_object_velocity(self, index):
        _, _, _, v, w = self._read_body(self._objects[index])
        return v, w

    def _write_object(self, index, pos, quat) -> None:
        self._write_body(self._objects[index], pos, quat, np.zeros(3), np.zeros(3))

    # ------------------------------------------------------------------ rendering
    def _view_projection(self, T_world_camera: np.ndarray, width: int, height: int, vfov_deg: float,
                         near: float, far: float):
        pb = self._pb
        eye = T_world_camera[:3, 3]
        forward = T_world_camera[:3, 2]
        up = -T_world_camera[:3, 1]
        view = pb.computeViewMatrix(eye.tolist(), (eye + forward).tolist(), up.tolist(), physicsClientId=self._client)
        proj = list(pb.computeProjectionMatrixFOV(vfov_deg, width / height, near, far, physicsClientId=self._client))
        # TinyRenderer samples pixel (u, v) half a pixel off the pinhole model in both axes (measured:
        # 0.5 mm mean error on an 8 cm box at 0.45 m); shifting the principal point by half a pixel
        # makes its rays those of CameraConfig.intrinsics (error < 1 um), like MuJoCo's.
        proj[8] += 1.0 / width
        proj[9] += 1.0 / height
        return view, proj

    def _raster(self, T_world_camera, width, height, vfov_deg, near, far, *, rgb: bool):
        pb = self._pb
        view, proj = self._view_projection(T_world_camera, width, height, vfov_deg, near, far)
        _, _, color, zbuf, seg = pb.getCameraImage(width, height, view, proj, renderer=pb.ER_TINY_RENDERER,
                                                   physicsClientId=self._client)
        zbuf = np.asarray(zbuf, dtype=np.float64).reshape(height, width)
        depth = far * near / (far - (far - near) * zbuf)
        seg = np.asarray(seg, dtype=np.int64).reshape(height, width)
        color = np.asarray(color, dtype=np.uint8).reshape(height, width, 4)[..., :3]
        return depth, seg, color

    def _render_depth_labels(self, camera: CameraConfig):
        T_wc = self.camera_pose_world(camera.name)
        depth, seg, _ = self._raster(T_wc, camera.width, camera.height, camera.vertical_fov_deg, camera.near,
                                     camera.far, rgb=False)
        labels = np.full(seg.shape, NO_RETURN_LABEL, dtype=np.int32)
        for uid, label in self._uid_label.items():
            labels[seg == uid] = label
        ground = plane_depth(camera, T_wc)
        hit = (labels > 0) & (depth < camera.far * 0.999)
        # Rendered robot/object surfaces in front of the analytic ground plane win; the rest is ground.
        use_render = hit & ((ground == 0) | (depth < ground))
        out = np.where(use_render, depth, ground).astype(np.float32)
        labels = np.where(use_render, labels, np.where(ground > 0, 0, NO_RETURN_LABEL)).astype(np.int32)
        return out, labels

    def render(self, width: int = 640, height: int = 480, camera: str = "overview") -> np.ndarray:
        """RGB image (height, width, 3) uint8 from the overview camera (or a named camera).

        TinyRenderer draws the robot and objects; the ground is shaded analytically (checker).
        """
        from .camera import CameraConfig as _Cam

        width, height = int(width), int(height)
        pos = self._read_base()[0]
        if camera == "overview":
            eye = np.array([0.9, -1.1, 0.75])
            forward = pos - eye
            forward /= np.linalg.norm(forward)
            right = np.cross(forward, [0.0, 0.0, 1.0])
            right /= np.linalg.norm(right)
            down = np.cross(forward, right)
            T = np.eye(4)
            T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = right, down, forward, eye
            vfov = 45.0
            config = _Cam(name="overview", width=width, height=height,
                          horizontal_fov_deg=float(np.degrees(2 * np.arctan(np.tan(np.radians(vfov / 2))
                                                                            * width / height))), far=10.0)
        else:
            T = self.camera_pose_world(camera)
            base = self._camera(camera)
            config = _Cam(name=camera, width=width, height=height, horizontal_fov_deg=base.horizontal_fov_deg,
                          far=10.0)
            vfov = config.vertical_fov_deg
        depth, seg, color = self._raster(T, width, height, vfov, 0.02, 10.0, rgb=True)
        ground = plane_depth(config, T)
        show_ground = (ground > 0) & ((seg < 0) | (depth > ground))
        K = config.intrinsics
        u, v = np.meshgrid(np.arange(width), np.arange(height))
        rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u, float)], -1)
        hits = T[:3, 3] + (rays * ground[..., None]) @ T[:3, :3].T
        checker = ((np.floor(hits[..., 0] / 0.25) + np.floor(hits[..., 1] / 0.25)) % 2).astype(bool)
        shade = np.where(checker[..., None], [140, 153, 166], [115, 128, 140]).astype(np.uint8)
        sky = np.array([200, 210, 225], dtype=np.uint8)
        image = np.where(show_ground[..., None], shade, np.where((seg < 0)[..., None], sky, color))
        return image.astype(np.uint8)

    def close(self) -> None:
        """Disconnect from the PyBullet server."""
        if self._client is not None and self._pb.isConnected(self._client):
            self._pb.disconnect(self._client)
        self._client = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # interpreter shutdown: the module may be gone already
            pass
