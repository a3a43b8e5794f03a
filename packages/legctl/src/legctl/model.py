"""Leg kinematics from a URDF (pinocchio via placo): feet, Jacobians, gravity torques, IK, COM Shift pose."""

from __future__ import annotations

import dataclasses
import math
import os

import numpy as np
import pinocchio as pin
import placo

from .chain import ChainKinematics
from .state import _FLOAT64, RobotState, matrix_to_quat, quat_to_matrix, yaw_matrix

__all__ = [
    "LEG_NAMES",
    "default_joint_names",
    "default_foot_frames",
    "LegKinematics",
    "IKResult",
    "COMShiftPose",
    "RobotModel",
    "UnreachableError",
]

LEG_NAMES = ("FL", "FR", "RL", "RR")
GRAVITY_WORLD = np.array([0.0, 0.0, -9.81])
_STAND_Q = np.tile([0.0, 0.9, -1.8], 4)  # the default IK seed (read only)
_STAND_Q.flags.writeable = False


class UnreachableError(ValueError):
    """Raised when a foot target cannot be reached within the joint limits."""


def default_joint_names(leg_names=LEG_NAMES) -> tuple[str, ...]:
    """12 joint names `{leg}_{hip|thigh|calf}_joint` in leg order (abduction, hip, knee)."""
    return tuple(f"{leg}_{part}_joint" for leg in leg_names for part in ("hip", "thigh", "calf"))


def default_foot_frames(leg_names=LEG_NAMES) -> tuple[str, ...]:
    """Foot frame names `{leg}_foot` (frames at the foot centre)."""
    return tuple(f"{leg}_foot" for leg in leg_names)


@dataclasses.dataclass(frozen=True, kw_only=True)
class LegKinematics:
    """Kinematic quantities of all four legs at one joint configuration, in the BASE frame."""

    foot_pos: np.ndarray  # (4,3) foot centres, base frame, m
    foot_vel: np.ndarray  # (4,3) J dq: foot velocity relative to the trunk, base frame, m/s
    jacobians: np.ndarray  # (4,3,3) d foot_pos / d q_leg (rows xyz, columns the leg's 3 joints)
    com: np.ndarray  # (3,) whole-body CoM, base frame, m
    gravity_torques: np.ndarray  # (12,) joint torques holding the legs against the given gravity, N m


@dataclasses.dataclass(frozen=True, kw_only=True)
class IKResult:
    """Outcome of a single-leg inverse kinematics solve."""

    q_leg: np.ndarray  # (3,) joint angles within the limits, rad
    foot_pos: np.ndarray  # (3,) foot position reached, base frame, m
    error: float  # distance to the target, m
    success: bool  # error below tolerance


@dataclasses.dataclass(frozen=True, kw_only=True)
class COMShiftPose:
    """Whole-body pose with three support feet fixed, CoM inside their triangle, trunk level."""

    lifted_leg: str
    base_pos: np.ndarray  # (3,) world
    base_quat: np.ndarray  # (4,) w x y z
    q: np.ndarray  # (12,)
    com: np.ndarray  # (3,) world
    support_margin: float  # signed distance of the CoM (xy) inside the support triangle, m
    foot_error: float  # worst support-foot displacement from its fixed position, m


class RobotModel:
    """A legged robot loaded from a URDF: leg naming, limits, mass properties and kinematics."""

    def __init__(self, urdf_path: str, leg_names=LEG_NAMES, joint_names=None, foot_frames=None,
                 base_link: str = "trunk"):
        """Prefer RobotModel.from_urdf; arguments as there."""
        if not os.path.isfile(urdf_path):
            raise FileNotFoundError(f"URDF not found: {urdf_path}")
        self.urdf_path = str(urdf_path)
        self.leg_names = tuple(leg_names)
        if len(self.leg_names) != 4:
            raise ValueError(f"expected 4 leg names, got {self.leg_names}")
        self.joint_names = tuple(joint_names) if joint_names is not None else default_joint_names(self.leg_names)
        self.foot_frames = tuple(foot_frames) if foot_frames is not None else default_foot_frames(self.leg_names)
        if len(self.joint_names) != 12 or len(self.foot_frames) != 4:
            raise ValueError("need 12 joint names and 4 foot frames")
        self.base_link = base_link
        self._placo = placo.RobotWrapper(self.urdf_path, placo.Flags.ignore_collisions)
        self.model = self._placo.model  # pinocchio model with a free-flyer root
        self.data = self.model.createData()
        missing = [n for n in self.joint_names if not self.model.existJointName(n)]
        if missing:
            raise ValueError(f"joints not in URDF {urdf_path}: {missing}")
        missing = [n for n in (*self.foot_frames, base_link) if not self.model.existFrame(n)]
        if missing:
            raise ValueError(f"frames not in URDF {urdf_path}: {missing}")
        joint_ids = [self.model.getJointId(n) for n in self.joint_names]
        self._idx_q = np.array([self.model.joints[j].idx_q for j in joint_ids])
        self._idx_v = np.array([self.model.joints[j].idx_v for j in joint_ids])
        self._foot_ids = [self.model.getFrameId(n) for n in self.foot_frames]
        self._zero12 = np.zeros(12)
        self._leg_cols = [self._idx_v[3 * leg:3 * leg + 3] for leg in range(4)]
        # Plain slices (views, no copies) when each leg's joints are contiguous in pinocchio's order.
        self._leg_cols = [slice(int(c[0]), int(c[0]) + 3) if np.array_equal(c, np.arange(c[0], c[0] + 3)) else c
                          for c in self._leg_cols]
        contiguous = np.array_equal(self._idx_v, np.arange(self._idx_v[0], self._idx_v[0] + 12))
        self._v_cols = slice(int(self._idx_v[0]), int(self._idx_v[0]) + 12) if contiguous else self._idx_v
        self._q_pin = pin.neutral(self.model)  # base at the identity: world quantities are base quantities
        self.mass = float(pin.computeTotalMass(self.model))
        self.joint_lower = self.model.lowerPositionLimit[self._idx_q].copy()
        self.joint_upper = self.model.upperPositionLimit[self._idx_q].copy()
        self.torque_limits = self.model.effortLimit[self._idx_v].copy()
        self.velocity_limits = self.model.velocityLimit[self._idx_v].copy()
        if not np.all(self.torque_limits > 0):
            raise ValueError("URDF joints need positive effort limits")
        # Hip (abduction joint) origins in the base frame, for footholds and reach.
        pin.forwardKinematics(self.model, self.data, self._q_pin)
        self.hip_positions = np.array([self.data.oMi[j].translation for j in joint_ids[0::3]])
        # Vectorised chain kinematics when the legs have the usual shape; pinocchio's algorithms otherwise.
        self._chain = ChainKinematics.from_pinocchio(self.model, joint_ids, self._foot_ids)
        if self._chain is not None:
            self.kinematics(self._zero12)  # load (or compile) the kernels now, not inside someone's control loop
            self.inverse_kinematics(self.leg_names[0], self.foot_positions_base(_STAND_Q)[0])

    def __deepcopy__(self, memo: dict) -> RobotModel:
        """Returns self: a loaded model never changes and its pinocchio data is scratch space filled anew by every
        call, so a copied controller shares its robot model (as it shares the robot)."""
        return self

    @classmethod
    def from_urdf(cls, urdf_path: str, leg_names=LEG_NAMES, joint_names=None, foot_frames=None,
                  base_link: str = "trunk") -> RobotModel:
        """Load a floating-base robot from urdf_path; joint_names (12, leg order) and foot_frames (4) default to
        `{leg}_{hip|thigh|calf}_joint` and `{leg}_foot`."""
        return cls(urdf_path, leg_names, joint_names, foot_frames, base_link)

    # --- naming ---------------------------------------------------------------------------------------
    def leg_index(self, leg: str) -> int:
        """Index (0..3) of a leg name; raises ValueError naming the unknown leg."""
        try:
            return self.leg_names.index(leg)
        except ValueError:
            raise ValueError(f"unknown leg {leg!r}; legs are {self.leg_names}") from None

    def leg_joints(self, leg: str) -> slice:
        """Slice of the 12-vector holding that leg's three joints."""
        i = self.leg_index(leg)
        return slice(3 * i, 3 * i + 3)

    # --- kinematics -----------------------------------------------------------------------------------
    def _check_q(self, q: np.ndarray, name: str = "q") -> np.ndarray:
        if q.__class__ is not np.ndarray or q.dtype is not _FLOAT64:  # the per-tick call skips the conversion
            q = np.asarray(q, dtype=np.float64)
        if q.shape != (12,) or not math.isfinite(q @ q):
            raise ValueError(f"{name} must be a finite (12,) vector, got shape {q.shape}")
        return q

    def kinematics(self, q: np.ndarray, dq: np.ndarray | None = None,
                   gravity_base: np.ndarray | None = None) -> LegKinematics:
        """Feet, Jacobians, CoM and gravity torques at joint angles q (12,); dq (12,) for foot velocities;
        gravity_base (3,) gravity in the base frame (default (0, 0, -9.81), a level trunk)."""
        q = self._check_q(q)
        dq = self._zero12 if dq is None else self._check_q(dq, "dq")
        g = GRAVITY_WORLD if gravity_base is None else np.asarray(gravity_base, dtype=np.float64)
        if self._chain is None:
            return self.kinematics_pinocchio(q, dq, g)
        foot_pos, foot_vel, jac, com, gravity = self._chain.compute(q, dq, g)
        return LegKinematics(foot_pos=foot_pos, foot_vel=foot_vel, jacobians=jac, com=com, gravity_torques=gravity)

    @property
    def uses_chain_kinematics(self) -> bool:
        """Whether kinematics() runs the vectorised leg chains (True) or pinocchio's algorithms (False)."""
        return self._chain is not None

    def kinematics_pinocchio(self, q: np.ndarray, dq: np.ndarray | None = None,
                             gravity_base: np.ndarray | None = None) -> LegKinematics:
        """kinematics() computed by pinocchio's own algorithms (the reference the fast path is tested against)."""
        q = self._check_q(q)
        dq = self._zero12 if dq is None else self._check_q(dq, "dq")
        g = GRAVITY_WORLD if gravity_base is None else np.asarray(gravity_base, dtype=np.float64)
        qp = self._q_pin
        qp[self._idx_q] = q
        model, data = self.model, self.data
        # One pass gives the CoM, its Jacobian and all joint Jacobians; gravity torques follow from the CoM
        # Jacobian (dV/dq = -m g^T J_com, exact for the joints of a floating-base tree).
        jac_com = pin.jacobianCenterOfMass(model, data, qp, False)
        pin.updateFramePlacements(model, data)
        frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        oMf = data.oMf
        foot_pos = np.array([oMf[f].translation for f in self._foot_ids])
        jac = np.array([pin.getFrameJacobian(model, data, f, frame)[:3, cols]
                        for f, cols in zip(self._foot_ids, self._leg_cols, strict=True)])
        foot_vel = (jac @ dq.reshape(4, 3, 1)).reshape(4, 3)
        gravity = -self.mass * (g @ jac_com[:, self._v_cols])
        return LegKinematics(foot_pos=foot_pos, foot_vel=foot_vel, jacobians=jac, com=data.com[0].copy(),
                             gravity_torques=gravity)

    def foot_positions_base(self, q: np.ndarray) -> np.ndarray:
        """(4,3) foot centres in the base frame for joint angles q (12,)."""
        q = self._check_q(q)
        qp = self._q_pin
        qp[self._idx_q] = q
        pin.framesForwardKinematics(self.model, self.data, qp)
        return np.array([self.data.oMf[f].translation for f in self._foot_ids])

    def foot_jacobians_base(self, q: np.ndarray) -> np.ndarray:
        """(4,3,3) foot Jacobians w.r.t. each leg's joints, base frame."""
        return self.kinematics(q).jacobians

    def foot_positions_world(self, base_pos: np.ndarray, base_quat: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(4,3) foot centres in the world for a base pose (position (3,), quaternion w x y z)."""
        rot = quat_to_matrix(base_quat)
        return self.foot_positions_base(q) @ rot.T + np.asarray(base_pos, dtype=np.float64)

    def foot_jacobians_world(self, base_quat: np.ndarray, q: np.ndarray) -> np.ndarray:
        """(4,3,3) foot Jacobians w.r.t. each leg's joints, world frame (trunk motion excluded)."""
        rot = quat_to_matrix(base_quat)
        return rot @ self.foot_jacobians_base(q)

    def foot_velocities_world(self, state: RobotState) -> np.ndarray:
        """(4,3) foot velocities in the world: v_base + omega x (R p) + R J dq."""
        kin = self.kinematics(state.q, state.dq)
        rot = state.rotation
        omega_w = rot @ state.base_ang_vel
        offsets = kin.foot_pos @ rot.T
        return state.base_lin_vel + np.cross(omega_w, offsets) + kin.foot_vel @ rot.T

    def com_base(self, q: np.ndarray) -> np.ndarray:
        """(3,) whole-body CoM in the base frame."""
        return self.kinematics(q).com

    def centroidal_inertia(self, q: np.ndarray) -> np.ndarray:
        """(3,3) composite rotational inertia about the CoM, base-frame axes, kg m^2 (legs locked at q)."""
        qp = self._q_pin.copy()
        qp[self._idx_q] = self._check_q(q)
        pin.ccrba(self.model, self.data, qp, np.zeros(self.model.nv))
        return np.array(self.data.Ig.inertia).copy()

    # --- inverse kinematics ---------------------------------------------------------------------------
    def inverse_kinematics(self, leg: str, target_base: np.ndarray, q_init: np.ndarray | None = None,
                           tol: float = 1e-4, max_iter: int = 60) -> IKResult:
        """Joint angles of one leg putting its foot at target_base (3,) (base frame, m), within joint limits.

        Damped Gauss-Newton from q_init (12,) (default the standing pose), projected on the joint limits,
        restarted from a second seed if it stalls. Never raises for an unreachable target: check success.
        """
        target = np.asarray(target_base, dtype=np.float64)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ValueError(f"target_base must be a finite (3,) vector, got {target}")
        sl = self.leg_joints(leg)
        li = self.leg_index(leg)
        lo, hi = self.joint_lower[sl], self.joint_upper[sl]
        stand = _STAND_Q
        seeds = [stand if q_init is None else self._check_q(q_init, "q_init"), stand]
        if self._chain is not None:
            q_leg, foot, error = self._chain.leg_inverse_kinematics(li, target, seeds[0], seeds[1], lo, hi, tol,
                                                                     max_iter)
            return IKResult(q_leg=q_leg, foot_pos=foot, error=error, success=error < max(tol, 1e-3))
        return self._inverse_kinematics_python(li, sl, target, seeds, tol, max_iter)

    def _inverse_kinematics_python(self, li: int, sl: slice, target: np.ndarray, seeds: list[np.ndarray],
                                   tol: float, max_iter: int) -> IKResult:
        """inverse_kinematics in numpy over kinematics(): the reference of the compiled kernel, and the path for
        models without chain kinematics."""
        lo, hi = self.joint_lower[sl], self.joint_upper[sl]
        best = None
        for seed in seeds:
            q = np.array(seed, dtype=np.float64)
            q[sl] = np.clip(q[sl], lo, hi)
            for _ in range(max_iter):
                kin = self.kinematics(q)
                err = target - kin.foot_pos[li]
                if np.linalg.norm(err) < tol:
                    break
                jac = kin.jacobians[li]
                damping = 1e-4 + 1e-2 * float(np.linalg.norm(err))
                step = np.linalg.solve(jac.T @ jac + damping * np.eye(3), jac.T @ err)
                q[sl] = np.clip(q[sl] + np.clip(step, -0.5, 0.5), lo, hi)
            foot = self.foot_positions_base(q)[li]
            error = float(np.linalg.norm(target - foot))
            if best is None or error < best.error:
                best = IKResult(q_leg=q[sl].copy(), foot_pos=foot, error=error, success=error < max(tol, 1e-3))
            if best.success:
                break
        return best

    def is_reachable(self, leg: str, target_base: np.ndarray, margin: float = 0.0) -> bool:
        """Whether the leg's foot can reach target_base (3,) (base frame) within the joint limits shrunk by
        margin (rad)."""
        res = self.inverse_kinematics(leg, target_base)
        if not res.success:
            return False
        sl = self.leg_joints(leg)
        return bool(np.all(res.q_leg >= self.joint_lower[sl] + margin - 1e-9)
                    and np.all(res.q_leg <= self.joint_upper[sl] - margin + 1e-9))

    # --- COM Shift ------------------------------------------------------------------------------------
    def com_shift_pose(self, lifted_leg: str, base_pos: np.ndarray, base_quat: np.ndarray, q: np.ndarray,
                       margin: float = 0.04, lifted_foot_world: np.ndarray | None = None,
                       iterations: int = 60, base_height: float | None = None) -> COMShiftPose:
        """Whole-body IK (placo): the three support feet stay where they are, the CoM (xy) moves inside their
        triangle by at least margin (m), the trunk stays level at its yaw and at its height, or at base_height
        (m, world z of the trunk origin) when given: a crouch. lifted_foot_world (3,) optionally places the lifted
        foot (soft task). Raises UnreachableError if the pose is infeasible."""
        li = self.leg_index(lifted_leg)
        q = self._check_q(q)
        base_pos = np.asarray(base_pos, dtype=np.float64)
        if base_height is not None and not (np.isfinite(base_height) and 0.0 < base_height):
            raise ValueError(f"base_height must be a positive finite height (m), got {base_height}")
        rot = quat_to_matrix(base_quat)
        yaw = float(np.arctan2(rot[1, 0], rot[0, 0]))
        robot = self._placo
        t_world_base = np.eye(4)
        t_world_base[:3, :3] = rot
        t_world_base[:3, 3] = base_pos
        robot.set_T_world_fbase(t_world_base)
        for name, value in zip(self.joint_names, q, strict=True):
            robot.set_joint(name, float(value))
        robot.update_kinematics()
        feet_world = self.foot_positions_world(base_pos, base_quat, q)
        support = [i for i in range(4) if i != li]
        solver = placo.KinematicsSolver(robot)
        solver.mask_fbase(False)
        solver.enable_joint_limits(True)
        for i in support:
            solver.add_position_task(self.foot_frames[i], feet_world[i]).configure(
                f"{self.foot_frames[i]}_fixed", "hard", 1.0)
        solver.add_orientation_task(self.base_link, yaw_matrix(yaw)).configure("trunk_level", "soft", 10.0)
        height_target = base_pos.copy()
        if base_height is not None:
            height_target[2] = float(base_height)
        height = solver.add_position_task(self.base_link, height_target)
        height.mask.set_axises("z")
        height.configure("trunk_height", "soft", 5.0)
        lifted_target = feet_world[li] if lifted_foot_world is None else np.asarray(lifted_foot_world)
        solver.add_position_task(self.foot_frames[li], lifted_target).configure("lifted_foot", "soft", 0.1)
        polygon = _clockwise([feet_world[i, :2] for i in support])
        solver.add_com_polygon_constraint(polygon, margin)
        solver.add_regularization_task(1e-4)
        for _ in range(iterations):
            solver.solve(True)
            robot.update_kinematics()
        t_final = robot.get_T_world_fbase()
        q_out = np.array([robot.get_joint(name) for name in self.joint_names])
        base_out = np.array(t_final[:3, 3])
        quat_out = matrix_to_quat(np.array(t_final[:3, :3]))
        feet_out = self.foot_positions_world(base_out, quat_out, q_out)
        foot_error = float(max(np.linalg.norm(feet_out[i] - feet_world[i]) for i in support))
        com = np.array(robot.com_world())
        inside = _signed_distance_inside(com[:2], [feet_world[i, :2] for i in support])
        if foot_error > 5e-3 or inside < margin - 5e-3 or not np.all(np.isfinite(q_out)):
            raise UnreachableError(
                f"COM shift for {lifted_leg} infeasible: support feet moved {foot_error * 1e3:.1f} mm, CoM "
                f"{inside * 1e3:.1f} mm inside the triangle (wanted {margin * 1e3:.0f} mm)")
        return COMShiftPose(lifted_leg=lifted_leg, base_pos=base_out, base_quat=quat_out, q=q_out, com=com,
                            support_margin=inside, foot_error=foot_error)


def _clockwise(points: list[np.ndarray]) -> list[np.ndarray]:
    """Order 2-D points clockwise (placo's polygon convention)."""
    pts = [np.asarray(p, dtype=np.float64) for p in points]
    centre = np.mean(pts, axis=0)
    angles = [np.arctan2(p[1] - centre[1], p[0] - centre[0]) for p in pts]
    return [pts[i] for i in np.argsort(angles)[::-1]]


def _signed_distance_inside(point: np.ndarray, polygon: list[np.ndarray]) -> float:
    """Distance of point to the nearest edge of a convex polygon, positive inside, negative outside."""
    pts = _clockwise(polygon)[::-1]  # counter-clockwise: inside is to the left of each edge
    best = np.inf
    for a, b in zip(pts, pts[1:] + pts[:1], strict=True):
        edge = b - a
        normal_left = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
        best = min(best, float(normal_left @ (point - a)))
    return best
