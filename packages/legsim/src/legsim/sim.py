"""The ``Simulator`` protocol, its state record, and the logic both backends share."""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from .camera import HEAD_CAMERA, CameraConfig, CameraFrame, DepthNoise, backproject
from .robot import GO1, RobotDescription, matrix_to_quat, quat_to_matrix
from .scene import SceneConfig, initial_object_pose

GRAVITY = np.array([0.0, 0.0, -9.81])
"""World gravity, m/s^2 (both backends)."""


@dataclass(frozen=True, kw_only=True)
class RobotState:
    """Proprioceptive state of the robot at one instant (fresh float64 arrays)."""

    time: float  # s
    base_pos: np.ndarray  # (3,) trunk origin, world, m
    base_quat: np.ndarray  # (4,) w x y z, trunk -> world
    base_lin_vel: np.ndarray  # (3,) trunk origin velocity, world, m/s
    base_ang_vel: np.ndarray  # (3,) trunk angular velocity, BASE frame, rad/s
    q: np.ndarray  # (12,) joint angles, JOINT_NAMES order, rad
    dq: np.ndarray  # (12,) joint speeds, rad/s
    foot_contact: np.ndarray  # (4,) bool, foot touches the ground
    foot_force: np.ndarray  # (4, 3) force of the ground on each foot, world, N
    imu_acc: np.ndarray  # (3,) specific force at the trunk origin, BASE frame (+9.81 z at rest), m/s^2
    imu_gyro: np.ndarray  # (3,) angular velocity, BASE frame, rad/s
    imu_quat: np.ndarray  # (4,) w x y z orientation estimate (ideal IMU: equals base_quat)


@runtime_checkable
class Simulator(Protocol):
    """What every backend offers; ``legsim.make`` returns one."""

    backend: str
    scene: SceneConfig
    robot: RobotDescription
    dt: float

    @property
    def time(self) -> float: ...
    @property
    def object_names(self) -> tuple[str, ...]: ...
    @property
    def camera_names(self) -> tuple[str, ...]: ...
    def state(self) -> RobotState: ...
    def joint_state(self) -> tuple[np.ndarray, np.ndarray]: ...
    def step(self, torques) -> None: ...
    def reset(self, seed: int | None = None) -> RobotState: ...
    def set_robot_state(self, base_pos, base_quat, q, dq=None, base_lin_vel=None, base_ang_vel=None) -> None: ...
    def object_pose(self, name: str) -> np.ndarray: ...
    def set_object_pose(self, name: str, T) -> None: ...
    def object_velocity(self, name: str) -> tuple[np.ndarray, np.ndarray]: ...
    def robot_contact_force(self, name: str) -> np.ndarray: ...
    def hold_base(self, T=None) -> None: ...
    def release_base(self) -> None: ...
    @property
    def base_held(self) -> bool: ...
    def apply_base_force(self, force, duration_s: float) -> None: ...
    def capture(self, camera: str = "head", noise: DepthNoise | None = None) -> CameraFrame: ...
    def camera_pose_base(self, camera: str = "head") -> np.ndarray: ...
    def render(self, width: int = 640, height: int = 480) -> np.ndarray: ...
    def close(self) -> None: ...


def pose_matrix(pos, quat_wxyz) -> np.ndarray:
    """T (4, 4) from a position (3,) and a quaternion (4,) w x y z."""
    T = np.eye(4)
    T[:3, :3] = quat_to_matrix(quat_wxyz)
    T[:3, 3] = pos
    return T


def check_pose(T, what: str) -> tuple[np.ndarray, np.ndarray]:
    """(position (3,), quaternion (4,) w x y z) of a 4x4 rigid transform; raises on bad input."""
    T = np.asarray(T, dtype=np.float64)
    if T.shape != (4, 4):
        raise ValueError(f"{what} must be a (4, 4) transform, got shape {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError(f"{what} contains NaN or inf")
    R = T[:3, :3]
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-5) or np.linalg.det(R) < 0:
        raise ValueError(f"{what} has a rotation block that is not a proper rotation")
    return T[:3, 3].copy(), matrix_to_quat(R)


def _vector(x, n: int, what: str) -> np.ndarray:
    arr = np.asarray(x, dtype=np.float64)
    if arr.shape != (n,):
        raise ValueError(f"{what} must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} contains NaN or inf: {arr}")
    return arr


class SimulatorBase(ABC):
    """Shared logic: input checks, torque clipping, IMU, base holding, external pushes, the camera.

    Backends implement the ``_``-prefixed primitives; everything public lives here so that both
    backends behave identically at the interface.
    """

    backend = "base"

    def __init__(self, scene: SceneConfig, *, dt: float, seed: int, robot: RobotDescription = GO1,
                 cameras: tuple[CameraConfig, ...] = (HEAD_CAMERA,)):
        if not (np.isfinite(dt) and 0 < dt <= 0.01):
            raise ValueError(f"dt must be in (0, 0.01] s, got {dt}")
        self.scene = scene
        self.robot = robot
        self.dt = float(dt)
        self._inv_dt = 1.0 / self.dt
        self._zero3 = np.zeros(3)
        self._cameras = {c.name: c for c in cameras}
        self._object_index = {o.name: i for i, o in enumerate(scene.objects)}
        self._torque_limits = robot.torque_limits
        self._neg_torque_limits = -self._torque_limits
        self._seed = int(seed)
        self._rng = np.random.default_rng(self._seed)
        self._steps = 0
        self._held_pose: tuple[np.ndarray, np.ndarray] | None = None
        self._snap_held_base = True  # off only to measure the constraint's own drift (tests)
        self._push_force = np.zeros(3)
        self._push_steps_left = 0
        self._prev_lin_vel = np.zeros(3)
        self._last_command = np.zeros(12)
        self._forces_valid = False

    # ------------------------------------------------------------------ backend primitives
    @abstractmethod
    def _physics_step(self, torques: np.ndarray, push_force: np.ndarray | None) -> None: ...
    @abstractmethod
    def _read_base(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(trunk position, quat w x y z, rotation (3, 3), linear velocity world, angular velocity base)."""
    @abstractmethod
    def _base_lin_vel(self) -> np.ndarray:
        """Trunk-origin linear velocity (3,), world frame."""
    @abstractmethod
    def _read_joints(self) -> tuple[np.ndarray, np.ndarray]: ...
    @abstractmethod
    def _read_foot_forces(self) -> np.ndarray: ...
    @abstractmethod
    def _read_foot_touching(self) -> np.ndarray:
        """(4,) bool: each foot within 1 mm of the ground (geometry only, no forces)."""
    @abstractmethod
    def _write_base(self, pos, quat, lin_vel, ang_vel_base) -> None: ...
    @abstractmethod
    def _write_joints(self, q, dq) -> None: ...
    @abstractmethod
    def _read_object(self, index: int) -> tuple[np.ndarray, np.ndarray]: ...
    @abstractmethod
    def _read_object_velocity(self, index: int) -> tuple[np.ndarray, np.ndarray]: ...
    @abstractmethod
    def _write_object(self, index: int, pos, quat) -> None: ...
    @abstractmethod
    def _read_robot_object_force(self, index: int) -> np.ndarray: ...
    @abstractmethod
    def _render_depth_labels(self, camera: CameraConfig) -> tuple[np.ndarray, np.ndarray]: ...
    @abstractmethod
    def _after_reset(self) -> None: ...
    @abstractmethod
    def _engage_hold(self, pos, quat) -> None:
        """Constrain the trunk frame to (pos (3,), quat w x y z) in the world (replacing any earlier hold)."""
    @abstractmethod
    def _disengage_hold(self) -> None:
        """Remove the trunk constraint of ``_engage_hold`` (no-op when none is active)."""

    # ------------------------------------------------------------------ accessors
    @property
    def time(self) -> float:
        """Simulation time since the last reset, s."""
        return self._steps * self.dt

    @property
    def object_names(self) -> tuple[str, ...]:
        """Names of the scene's objects, in scene order."""
        return tuple(self._object_index)

    @property
    def camera_names(self) -> tuple[str, ...]:
        """Names of the cameras ``capture`` accepts."""
        return tuple(self._cameras)

    @property
    def base_held(self) -> bool:
        """Whether the trunk is currently held fixed in space."""
        return self._held_pose is not None

    @property
    def label_names(self) -> dict[int, str]:
        """Segmentation label id -> name: 0 ground, 1 robot, 2.. objects in scene order."""
        names = {0: "ground", 1: "robot"}
        names.update({2 + i: name for name, i in self._object_index.items()})
        return names

    def state(self) -> RobotState:
        """The robot's current state (fresh arrays, never views of simulator memory)."""
        pos, quat, rot, lin_vel, ang_vel = self._read_base()
        q, dq = self._read_joints()
        if self._forces_valid:
            forces = self._read_foot_forces()
            contact = forces[:, 2] > 1e-6
            # Finite difference over the last step of the trunk-origin velocity (both backends).
            accel = (lin_vel - self._prev_lin_vel) * self._inv_dt
        else:
            # Placed but not stepped yet: no solver forces exist; report geometric contact.
            forces = np.zeros((4, 3))
            contact = self._read_foot_touching()
            accel = self._zero3
        specific_force = rot.T @ (accel - GRAVITY)
        return RobotState(
            time=self.time,
            base_pos=pos,
            base_quat=quat,
            base_lin_vel=lin_vel,
            base_ang_vel=ang_vel,
            q=q,
            dq=dq,
            foot_contact=contact,
            foot_force=forces,
            imu_acc=specific_force,
            imu_gyro=ang_vel.copy(),
            imu_quat=quat.copy(),
        )

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Returns joint angles (12,) rad and speeds (12,) rad/s in JOINT_NAMES order (fresh arrays).

        The cheap part of state(), for control loops that already know the trunk (e.g. while it is held).
        """
        return self._read_joints()

    # ------------------------------------------------------------------ stepping
    @staticmethod
    def _validated(torques) -> np.ndarray:
        tau = np.array(torques, dtype=np.float64)  # a copy: the caller may reuse its buffer
        if tau.shape != (12,):
            raise ValueError(f"torques must have shape (12,) in JOINT_NAMES order, got {tau.shape}")
        # Fast path: the dot product is finite iff every entry is (barring overflow past 1e150).
        if not math.isfinite(tau.dot(tau)) and not np.isfinite(tau).all():
            raise ValueError(f"torques contain NaN or inf: {tau}")
        return tau

    def check_torques(self, torques) -> np.ndarray:
        """``torques`` as a new (12,) float64 array clipped to the torque limits; raises on bad input."""
        return np.clip(self._validated(torques), self._neg_torque_limits, self._torque_limits)

    def step(self, torques) -> None:
        """Advance one ``dt`` with joint ``torques`` (12,), N m, clipped to ``GO1.torque_limits``."""
        tau = self._validated(torques)
        push = None
        if self._push_steps_left > 0:
            push = self._push_force
            self._push_steps_left -= 1
        self._prev_lin_vel = self._base_lin_vel()
        # Backends clip to the limits (MuJoCo through the motors' ctrlrange, Bullet explicitly).
        self._physics_step(tau, push)
        self._last_command = tau
        self._forces_valid = True
        self._steps += 1
        if self._held_pose is not None and self._snap_held_base:
            # The constraint already carried the dynamics (the trunk moved < 1e-6 m, see
            # test_contract); restoring the pose exactly keeps the solver's residual from accumulating.
            self._write_base(self._held_pose[0], self._held_pose[1], self._zero3, self._zero3)

    @property
    def last_torques(self) -> np.ndarray:
        """The torques (12,) applied in the last step, after clipping, N m."""
        return np.clip(self._last_command, self._neg_torque_limits, self._torque_limits)

    # ------------------------------------------------------------------ placement
    def reset(self, seed: int | None = None) -> RobotState:
        """Restore the scene's initial state; ``seed`` re-seeds the noise generator. Returns the state."""
        if seed is not None:
            self._seed = int(seed)
        self._rng = np.random.default_rng(self._seed)
        self._steps = 0
        self._held_pose = None
        self._push_steps_left = 0
        self._last_command = np.zeros(12)
        self._after_reset()
        q = self.robot.standing_q if self.scene.robot_q is None else np.asarray(self.scene.robot_q, float)
        self._place_robot(np.asarray(self.scene.robot_base_position, float),
                          np.asarray(self.scene.robot_base_quat, float), q, np.zeros(12), np.zeros(3), np.zeros(3))
        for i, obj in enumerate(self.scene.objects):
            pos, quat = initial_object_pose(obj)
            self._write_object(i, pos, quat)
        self._sync()
        return self.state()

    def _sync(self) -> None:  # noqa: B027 (optional hook: PyBullet needs no recompute)
        """Recompute derived quantities (kinematics, contacts) after a write; backends override."""

    def _place_robot(self, pos, quat, q, dq, lin_vel, ang_vel_base) -> None:
        self._forces_valid = False
        self._write_base(pos, quat / np.linalg.norm(quat), lin_vel, ang_vel_base)
        self._write_joints(q, dq)

    def set_robot_state(self, base_pos, base_quat, q, dq=None, base_lin_vel=None, base_ang_vel=None) -> None:
        """Place the robot: trunk pose (world, quat w x y z), joints (12,), optional velocities."""
        pos = _vector(base_pos, 3, "base_pos")
        quat = _vector(base_quat, 4, "base_quat")
        if np.linalg.norm(quat) < 1e-9:
            raise ValueError("base_quat has zero norm")
        q = _vector(q, 12, "q")
        dq = np.zeros(12) if dq is None else _vector(dq, 12, "dq")
        lin = np.zeros(3) if base_lin_vel is None else _vector(base_lin_vel, 3, "base_lin_vel")
        ang = np.zeros(3) if base_ang_vel is None else _vector(base_ang_vel, 3, "base_ang_vel")
        self._place_robot(pos, quat, q, dq, lin, ang)
        if self._held_pose is not None:
            # A held trunk stays held, at its new pose.
            self._held_pose = (pos.copy(), quat / np.linalg.norm(quat))
            self._engage_hold(*self._held_pose)
        self._sync()

    def _index(self, name: str) -> int:
        try:
            return self._object_index[name]
        except KeyError:
            raise KeyError(f"unknown object {name!r}; scene objects are {list(self._object_index)}") from None

    def object_pose(self, name: str) -> np.ndarray:
        """T_world_object (4, 4) of the object called ``name``."""
        pos, quat = self._read_object(self._index(name))
        return pose_matrix(pos, quat)

    def object_velocity(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(linear (3,), angular (3,)) velocity of the object's frame origin, world frame."""
        return self._read_object_velocity(self._index(name))

    def robot_contact_force(self, name: str) -> np.ndarray:
        """Total contact force (3,) the robot exerted on object ``name`` in the last step, world, N
        (zero right after a reset or placement)."""
        index = self._index(name)
        if not self._forces_valid:
            return np.zeros(3)
        return self._read_robot_object_force(index)

    def set_object_pose(self, name: str, T) -> None:
        """Place object ``name`` at T_world_object (4, 4), at rest."""
        index = self._index(name)
        pos, quat = check_pose(T, f"pose of object {name!r}")
        self._write_object(index, pos, quat)
        self._forces_valid = False
        self._sync()

    def hold_base(self, T=None) -> None:
        """Fix the trunk at T_world_base (4, 4) (default: where it is) until ``release_base``.

        The trunk is welded to the world by a constraint the solver enforces together with the joints
        and contacts (MuJoCo: an equality weld to a mocap anchor; PyBullet: a fixed constraint), so
        the legs move with the dynamics of a fixed-base robot (the proxy fidelity of DESIGN.md).
        After each step the pose is restored exactly and the trunk velocity zeroed, which removes
        the solver's sub-micrometre residual.
        """
        if T is None:
            pos, quat, _, _, _ = self._read_base()
        else:
            pos, quat = check_pose(T, "hold_base pose")
        quat = quat / np.linalg.norm(quat)
        self._held_pose = (pos, quat)
        q, dq = self._read_joints()
        self._place_robot(pos, quat, q, dq, np.zeros(3), np.zeros(3))
        self._engage_hold(pos, quat)
        self._sync()

    def release_base(self) -> None:
        """Let the trunk move freely again (no-op when it is not held)."""
        if self._held_pose is not None:
            self._disengage_hold()
        self._held_pose = None

    def apply_base_force(self, force, duration_s: float) -> None:
        """Push the trunk's centre of mass with ``force`` (3,) N, world frame, for ``duration_s`` s."""
        force = _vector(force, 3, "force")
        if not (np.isfinite(duration_s) and duration_s >= 0):
            raise ValueError(f"duration_s must be finite and >= 0, got {duration_s}")
        self._push_force = force
        self._push_steps_left = int(round(duration_s / self.dt))

    # ------------------------------------------------------------------ camera
    def _camera(self, name: str) -> CameraConfig:
        try:
            return self._cameras[name]
        except KeyError:
            raise KeyError(f"unknown camera {name!r}; cameras are {list(self._cameras)}") from None

    def camera_pose_base(self, camera: str = "head") -> np.ndarray:
        """T_base_camera (4, 4) of ``camera`` (optical frame: x right, y down, z forward)."""
        return self._camera(camera).pose_base

    def camera_pose_world(self, camera: str = "head") -> np.ndarray:
        """T_world_camera (4, 4) of ``camera`` at the trunk's current pose."""
        pos, _, rot, _, _ = self._read_base()
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = rot, pos
        return T @ self._camera(camera).pose_base

    def capture(self, camera: str = "head", noise: DepthNoise | None = None) -> CameraFrame:
        """Depth (H, W) m, segmentation (H, W) and the labelled point cloud in the BASE frame."""
        config = self._camera(camera)
        if noise is not None and not isinstance(noise, DepthNoise):
            raise TypeError(f"noise must be a legsim.DepthNoise or None, got {type(noise).__name__}")
        depth, labels = self._render_depth_labels(config)
        if noise is not None:
            rng = self._rng if noise.seed is None else np.random.default_rng(noise.seed)
            noise.apply(depth, labels, rng)
        points, point_labels = backproject(depth, labels, config)
        return CameraFrame(
            depth=depth,
            segmentation=labels,
            label_names=self.label_names,
            points=points,
            point_labels=point_labels,
            camera_pose_base=config.pose_base,
            intrinsics=config.intrinsics,
            time=self.time,
        )

    def close(self) -> None:  # noqa: B027 (optional hook; backends with resources override it)
        """Release the simulator's resources."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
