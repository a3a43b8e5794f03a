"""The one Unitree Go1 description: kinematics, inertia, limits and collision primitives.

Every number comes from the public Go1 figures collected in ``shared/REFERENCES.md`` (the MuJoCo
Menagerie masses and inertias, the Unitree kinematics and limits). Both the URDF (for legctl's
kinematics and for PyBullet) and the MJCF (for MuJoCo) are generated from this one object, so both
simulators and the controller see one robot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LEG_NAMES: tuple[str, ...] = ("FL", "FR", "RL", "RR")
"""Leg order used everywhere: front-left, front-right, rear-left, rear-right."""

JOINT_KINDS: tuple[str, ...] = ("hip", "thigh", "calf")
"""Joints per leg in Unitree naming: hip = abduction, thigh = hip flexion, calf = knee."""

JOINT_NAMES: tuple[str, ...] = tuple(f"{leg}_{kind}_joint" for leg in LEG_NAMES for kind in JOINT_KINDS)
"""The 12 actuated joints, in leg order, (abduction, hip, knee) per leg."""

FOOT_NAMES: tuple[str, ...] = tuple(f"{leg}_foot" for leg in LEG_NAMES)
"""Foot link / frame names; each frame sits at the centre of the foot sphere."""

STANDING_LEG_Q: tuple[float, float, float] = (0.0, 0.9, -1.8)
"""Per-leg standing configuration (abduction, hip, knee) in rad."""


def quat_to_matrix(quat_wxyz) -> np.ndarray:
    """Rotation matrix (3, 3) of a unit quaternion given as (w, x, y, z)."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float) / np.linalg.norm(quat_wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_to_quat(rot) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w >= 0 of a rotation matrix (3, 3)."""
    m = np.asarray(rot, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = np.array([0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s])
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = np.array([(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s])
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = np.array([(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s])
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = np.array([(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s])
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def rpy_to_matrix(rpy) -> np.ndarray:
    """Rotation matrix of URDF roll-pitch-yaw angles (fixed-axis X, then Y, then Z)."""
    r, p, y = rpy
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    return rz @ ry @ rx


@dataclass(frozen=True, kw_only=True)
class Inertial:
    """Mass properties of one link, expressed in the link frame."""

    mass: float
    com: tuple[float, float, float]
    # Full inertia tensor about the COM: (ixx, iyy, izz, ixy, ixz, iyz), kg m^2.
    inertia: tuple[float, float, float, float, float, float]

    @property
    def inertia_matrix(self) -> np.ndarray:
        """Inertia tensor (3, 3) about the COM, link axes, kg m^2."""
        ixx, iyy, izz, ixy, ixz, iyz = self.inertia
        return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])

    @staticmethod
    def from_principal(mass, com, diag, quat_wxyz) -> Inertial:
        """Build from principal moments ``diag`` whose axes are rotated by ``quat_wxyz``."""
        rot = quat_to_matrix(quat_wxyz)
        full = rot @ np.diag(diag) @ rot.T
        return Inertial(
            mass=float(mass),
            com=tuple(float(c) for c in com),
            inertia=tuple(float(v) for v in (full[0, 0], full[1, 1], full[2, 2], full[0, 1], full[0, 2], full[1, 2])),
        )

    def mirrored(self, axis: int) -> Inertial:
        """The same link reflected through the plane normal to ``axis`` (0 = x, 1 = y)."""
        flip = np.ones(3)
        flip[axis] = -1.0
        full = np.diag(flip) @ self.inertia_matrix @ np.diag(flip)
        com = np.asarray(self.com) * flip
        return Inertial(
            mass=self.mass,
            com=tuple(float(c) for c in com),
            inertia=tuple(float(v) for v in (full[0, 0], full[1, 1], full[2, 2], full[0, 1], full[0, 2], full[1, 2])),
        )


@dataclass(frozen=True, kw_only=True)
class CollisionShape:
    """One collision primitive attached to a link (the same in URDF and MJCF)."""

    kind: str  # "box" | "cylinder" | "sphere"
    # box: full edge lengths (x, y, z); cylinder: (radius, length along local z); sphere: (radius,).
    size: tuple[float, ...]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True, kw_only=True)
class LinkSpec:
    """A link and the joint that attaches it to its parent."""

    name: str
    parent: str | None
    joint_name: str | None = None
    joint_type: str = "fixed"  # "revolute" | "fixed" (the trunk has none: floating base)
    joint_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    joint_axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0
    velocity: float = 0.0
    inertial: Inertial
    collisions: tuple[CollisionShape, ...] = ()


@dataclass(frozen=True, kw_only=True)
class RobotDescription:
    """A floating-base legged robot: links in tree order plus the figures controllers need."""

    name: str
    links: tuple[LinkSpec, ...]
    leg_names: tuple[str, ...]
    joint_names: tuple[str, ...]
    foot_names: tuple[str, ...]
    base_link: str
    foot_radius: float
    foot_friction: float
    hip_offset: tuple[float, float, float]  # FL hip joint in the trunk frame; others by symmetry
    thigh_offset: float  # hip -> thigh lateral offset (+ for left legs)
    thigh_length: float
    calf_length: float
    standing_leg_q: tuple[float, float, float]
    joint_damping: float  # viscous, N m s / rad (0: none, so both simulators agree)
    # Rotor inertia reflected at each joint, kg m^2. Zero because PyBullet cannot model it and
    # the two backends must carry the same robot.
    joint_armature: float

    def link(self, name: str) -> LinkSpec:
        """The link named ``name``."""
        for spec in self.links:
            if spec.name == name:
                return spec
        raise KeyError(f"unknown link {name!r}; links are {[s.name for s in self.links]}")

    def _joint_specs(self) -> list[LinkSpec]:
        by_joint = {s.joint_name: s for s in self.links if s.joint_name}
        return [by_joint[j] for j in self.joint_names]

    @property
    def mass(self) -> float:
        """Total mass, kg."""
        return float(sum(s.inertial.mass for s in self.links))

    @property
    def torque_limits(self) -> np.ndarray:
        """Symmetric joint torque limits (12,), N m, in JOINT_NAMES order."""
        return np.array([s.effort for s in self._joint_specs()])

    @property
    def velocity_limits(self) -> np.ndarray:
        """Joint speed limits (12,), rad/s."""
        return np.array([s.velocity for s in self._joint_specs()])

    @property
    def joint_lower(self) -> np.ndarray:
        """Lower joint position limits (12,), rad."""
        return np.array([s.lower for s in self._joint_specs()])

    @property
    def joint_upper(self) -> np.ndarray:
        """Upper joint position limits (12,), rad."""
        return np.array([s.upper for s in self._joint_specs()])

    @property
    def standing_q(self) -> np.ndarray:
        """Standing joint configuration (12,), rad."""
        return np.tile(np.asarray(self.standing_leg_q, dtype=float), len(self.leg_names))

    def hip_position(self, leg: str) -> np.ndarray:
        """Position (3,) of the hip (abduction) joint of ``leg`` in the trunk frame, m."""
        return np.asarray(self.link(f"{leg}_hip").joint_origin, dtype=float)

    def foot_position_leg(self, leg: str, q_leg) -> np.ndarray:
        """Foot-centre position (3,) in the trunk frame for leg joint angles ``q_leg`` (3,), rad."""
        q0, q1, q2 = np.asarray(q_leg, dtype=float)
        side = 1.0 if leg[1] == "L" else -1.0
        # Thigh-frame position of the foot: thigh and calf rotate about y.
        x = -self.thigh_length * np.sin(q1) - self.calf_length * np.sin(q1 + q2)
        z = -self.thigh_length * np.cos(q1) - self.calf_length * np.cos(q1 + q2)
        p_hip = np.array([x, side * self.thigh_offset, z])
        c, s = np.cos(q0), np.sin(q0)
        rot_x = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
        return self.hip_position(leg) + rot_x @ p_hip

    def leg_ik(self, leg: str, foot_trunk) -> np.ndarray:
        """Joint angles (3,) rad that put the foot centre of ``leg`` at ``foot_trunk`` (3,), trunk frame, m
        (knee-backward branch); raises ValueError when the point is out of reach."""
        p = np.asarray(foot_trunk, dtype=float) - self.hip_position(leg)
        offset = self.thigh_offset if leg[1] == "L" else -self.thigh_offset
        l1, l2 = self.thigh_length, self.calf_length
        yz2 = p[1] ** 2 + p[2] ** 2 - offset**2
        if yz2 <= 0:
            raise ValueError(f"foot target {foot_trunk} is inside the abduction offset of {leg}")
        depth = np.sqrt(yz2)
        # (y, z) of the foot is the abduction rotation of (offset, -depth).
        q0 = np.arctan2(p[2], p[1]) - np.arctan2(-depth, offset)
        q0 = (q0 + np.pi) % (2 * np.pi) - np.pi
        x, z = p[0], -depth
        cos_knee = (x * x + z * z - l1 * l1 - l2 * l2) / (2 * l1 * l2)
        if not -1.0 <= cos_knee <= 1.0:
            raise ValueError(f"foot target {foot_trunk} is out of reach of leg {leg}")
        q2 = -np.arccos(cos_knee)
        q1 = np.arctan2(-x, -z) - np.arctan2(l2 * np.sin(q2), l1 + l2 * np.cos(q2))
        return np.array([q0, q1, q2])


def _go1() -> RobotDescription:
    hip_x, hip_y = 0.1881, 0.04675
    thigh_offset, thigh_len, calf_len = 0.08, 0.213, 0.213
    foot_radius = 0.023
    abd = dict(lower=-0.863, upper=0.863, effort=23.7, velocity=30.1)
    hip = dict(lower=-0.686, upper=4.501, effort=23.7, velocity=30.1)
    knee = dict(lower=-2.818, upper=-0.888, effort=35.55, velocity=20.06)

    # Menagerie (FR leg) mass properties; other legs are reflections of these.
    trunk_inertial = Inertial.from_principal(
        5.204, (0.0223, 0.002, -0.0005), (0.0716565, 0.0630105, 0.0168101),
        (-0.00342088, 0.705204, 0.000106698, 0.708996),
    )
    hip_fr = Inertial.from_principal(
        0.68, (-0.0049166, 0.00762615, -8.865e-05), (0.000734064, 0.000468438, 0.000398719),
        (0.507341, 0.514169, 0.495027, 0.482891),
    )
    thigh_fr = Inertial.from_principal(
        1.009, (-0.00304722, 0.019315, -0.0305004), (0.00478717, 0.00460903, 0.000709268),
        (0.65243, -0.0272313, 0.0775126, 0.753383),
    )
    calf = Inertial.from_principal(
        0.195862, (0.00429862, 0.000976676, -0.146197), (0.00149767, 0.00148468, 3.58427e-05),
        (0.691246, 0.00357467, 0.00511118, 0.722592),
    )
    # The foot frame is its own (welded) link so that URDF and MJCF share the frame name; a
    # negligible mass keeps PyBullet and pinocchio happy with a non-degenerate link.
    foot = Inertial(mass=1e-3, com=(0.0, 0.0, 0.0), inertia=(1e-7, 1e-7, 1e-7, 0.0, 0.0, 0.0))

    half_pi = float(np.pi / 2)
    links: list[LinkSpec] = [
        LinkSpec(
            name="trunk",
            parent=None,
            inertial=trunk_inertial,
            collisions=(CollisionShape(kind="box", size=(0.44, 0.19, 0.11)),),
        )
    ]
    for leg in LEG_NAMES:
        front = leg[0] == "F"
        left = leg[1] == "L"
        sx, sy = (1.0 if front else -1.0), (1.0 if left else -1.0)
        hip_inertial = hip_fr
        thigh_inertial = thigh_fr
        if left:
            hip_inertial = hip_inertial.mirrored(1)
            thigh_inertial = thigh_inertial.mirrored(1)
        if not front:
            hip_inertial = hip_inertial.mirrored(0)
        links += [
            LinkSpec(
                name=f"{leg}_hip",
                parent="trunk",
                joint_name=f"{leg}_hip_joint",
                joint_type="revolute",
                joint_origin=(sx * hip_x, sy * hip_y, 0.0),
                joint_axis=(1.0, 0.0, 0.0),
                inertial=hip_inertial,
                collisions=(
                    CollisionShape(kind="cylinder", size=(0.046, 0.04), pos=(0.0, sy * 0.045, 0.0),
                                   rpy=(half_pi, 0.0, 0.0)),
                ),
                **abd,
            ),
            LinkSpec(
                name=f"{leg}_thigh",
                parent=f"{leg}_hip",
                joint_name=f"{leg}_thigh_joint",
                joint_type="revolute",
                joint_origin=(0.0, sy * thigh_offset, 0.0),
                joint_axis=(0.0, 1.0, 0.0),
                inertial=thigh_inertial,
                collisions=(CollisionShape(kind="box", size=(0.035, 0.03, 0.19), pos=(-0.012, 0.0, -0.105)),),
                **hip,
            ),
            LinkSpec(
                name=f"{leg}_calf",
                parent=f"{leg}_thigh",
                joint_name=f"{leg}_calf_joint",
                joint_type="revolute",
                joint_origin=(0.0, 0.0, -thigh_len),
                joint_axis=(0.0, 1.0, 0.0),
                inertial=calf,
                collisions=(CollisionShape(kind="box", size=(0.02, 0.02, 0.16), pos=(0.008, 0.0, -0.1)),),
                **knee,
            ),
            LinkSpec(
                name=f"{leg}_foot",
                parent=f"{leg}_calf",
                joint_name=f"{leg}_foot_fixed",
                joint_type="fixed",
                joint_origin=(0.0, 0.0, -calf_len),
                inertial=foot,
                collisions=(CollisionShape(kind="sphere", size=(foot_radius,)),),
            ),
        ]
    return RobotDescription(
        name="go1",
        links=tuple(links),
        leg_names=LEG_NAMES,
        joint_names=JOINT_NAMES,
        foot_names=FOOT_NAMES,
        base_link="trunk",
        foot_radius=foot_radius,
        foot_friction=0.8,
        hip_offset=(hip_x, hip_y, 0.0),
        thigh_offset=thigh_offset,
        thigh_length=thigh_len,
        calf_length=calf_len,
        standing_leg_q=STANDING_LEG_Q,
        joint_damping=0.0,
        joint_armature=0.0,
    )


GO1: RobotDescription = _go1()
"""The Unitree Go1 (12.74 kg, Menagerie masses)."""
