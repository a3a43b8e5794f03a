"""The loco-manipulation controller: the paper's FSM around a convex MPC, with impedance-controlled legs.

QP Stand -> COM Shift -> Manipulation -> Post-Act COM Shift -> (Walking ->) QP Stand. `step(state)` is called
every simulator step (1 kHz) and returns 12 joint torques; stance legs get tau = g(q) - J^T R^T f with f from
the MPC (re-solved every `mpc.solve_every` steps, or when the contact set changes), the manipulating or
swinging leg gets Cartesian impedance control plus gravity compensation.
"""

from __future__ import annotations

import dataclasses
import math
from collections import deque

import numpy as np

from .estimation import make_estimator
from .gait import GaitConfig, GaitSchedule, bezier_swing, min_jerk, raibert_foothold
from .impedance import (
    ImpedanceGains,
    clip_torques,
    one_leg_torques,
    whole_body_torques,
)
from .model import COMShiftPose, RobotModel, UnreachableError
from .mpc import GRAVITY, ConvexMPC, MPCConfig, MPCError, StandQPConfig, solve_stand_qp
from .state import RobotState, cross3, quat_to_rpy, wrap_angle, yaw_matrix
from .trajectory import FootTrajectory, Segment

__all__ = [
    "ControllerConfig",
    "ControllerEvent",
    "LocoManipController",
    "LegImpedanceExecutor",
    "default_config",
    "crouch_levels",
    "manipulation_pose",
    "reachable_contacts",
    "FSM_STATES",
]

FSM_STATES = ("qp_stand", "com_shift", "manipulation", "post_com_shift", "walking", "fallen")
MANIPULATION_LEGS = ("FL", "FR")
_GRAVITY_WORLD = np.array([0.0, 0.0, -GRAVITY])
_ZERO3 = np.zeros(3)  # shared by every tick that needs a zero vector
_ZERO3.flags.writeable = False


@dataclasses.dataclass(frozen=True, kw_only=True)
class ControllerConfig:
    """All controller settings (SI units); `default_config()` gives the paper's gains and weights."""

    dt: float = 0.001  # control period = simulator step, s
    stand_height: float = 0.28  # trunk origin above the ground, m
    # Input blocking 2 x 25 ms equals the 50 ms force-update period: the QP plans exactly what is executed.
    mpc: MPCConfig = MPCConfig(dt=0.025, horizon=10, solve_every=50, input_blocking=2)
    stand_qp: StandQPConfig = StandQPConfig()
    gains: ImpedanceGains = ImpedanceGains()  # manipulating leg (paper: Kp 450, Kd 10)
    swing_gains: ImpedanceGains = ImpedanceGains()  # walking swing legs
    gait: GaitConfig = GaitConfig()
    com_shift_margin: float = 0.05  # m, CoM inside the support triangle
    com_shift_time: float = 0.8  # s
    lift_height: float = 0.06  # m, foot raised before moving to the pre-contact point
    lift_time: float = 0.4  # s
    precontact_offset: float = 0.04  # m, pre-contact point before the contact along the approach
    approach_speed: float = 0.4  # m/s, lifted point -> pre-contact
    # m: when > 0, the lifted foot travels at least this far above the contact (e.g. 0.035, the foot radius plus
    # 1.5 cm) before it descends onto the pre-contact point, and again on the way home; a contact on an object's
    # top edge, above the lift height, otherwise has the foot strike the object's near top edge on the way in.
    # 0 (default, as before 0.1.4): a straight line from the lifted point to the pre-contact point.
    approach_clearance: float = 0.0
    # m: when > 0 and a contact (or its pre-contact point) is out of the leg's reach from the level COM-shifted
    # trunk, the COM shift also lowers the trunk, by half this and then all of it, and the manipulation runs from
    # the first crouch that reaches. A 5 cm crouch lengthens a front foot's forward reach at 3 cm above the ground
    # by about 4 cm (IK, Go1). Post-Act COM Shift stands back up. 0 (default): the trunk keeps its height.
    reach_crouch: float = 0.0
    # m: when > 0, the reach test also asks that the foot reach this far along the motion past the contact (or the
    # motion's length, if shorter), from the same COM-shifted pose. The push is clamped sample by sample to the
    # workspace, so a contact at the edge of it passes the test with a push that goes nowhere: a caller that sends
    # the foot centre short of the surface (a standoff) sets this to the standoff plus the depth a push must reach.
    # 0 (default, as before 0.1.11): the pre-contact point and the contact only.
    push_reach: float = 0.0
    touch_time: float = 0.25  # s, pre-contact -> contact
    push_speed: float = 0.15  # m/s along the motion vector
    push_hold_time: float = 0.3  # s at the end of the push
    retract_time: float = 0.4  # s
    place_time: float = 0.6  # s, per move of a held foot (lift_leg)
    manipulation_timeout: float = 10.0  # s
    walk_speed: float = 0.25  # m/s, maximum commanded base speed
    walk_yaw_rate: float = 0.5  # rad/s, maximum commanded yaw rate
    walk_position_gain: float = 1.5  # 1/s, velocity command per metre of error
    walk_yaw_gain: float = 1.5  # 1/s
    walk_position_tolerance: float = 0.02  # m
    walk_yaw_tolerance: float = 0.03  # rad
    walk_timeout: float = 40.0  # s
    # A trot's small-velocity tracking leaves the base a centimetre or two from the target: within this distance
    # (and twice the yaw tolerance), a walk that has not got closer by walk_stall_progress for walk_stall_time
    # stops there and reports how far off it is, rather than trotting in place until the timeout.
    walk_stall_distance: float = 0.04  # m
    walk_stall_progress: float = 0.002  # m
    walk_stall_time: float = 1.0  # s
    settle_time: float = 0.5  # s in post-act COM shift / after walking before "done"
    fall_tilt: float = float(np.radians(45.0))
    fall_height: float = 0.12  # m
    limp_damping: float = 0.5  # N m s / rad once fallen
    # N s/m: stance-foot damping relative to the trunk at 1 kHz; with forces held 50 ms, 10 left a slowly
    # growing roll oscillation in MuJoCo, 30 damps it (measured, see BENCHMARKS.md).
    stance_kd: tuple[float, float, float] = (30.0, 30.0, 30.0)
    stand_kp: tuple[float, float, float] = (400.0, 400.0, 600.0)  # stand-QP fallback PD on the CoM
    stand_kd: tuple[float, float, float] = (40.0, 40.0, 60.0)
    stand_rot_kp: float = 200.0
    stand_rot_kd: float = 20.0
    # Feed the manipulating foot's impedance force back into the MPC as a known external force on the trunk
    # (the reaction of what the foot pushes), so the stance legs brace against it.
    compensate_foot_force: bool = True
    foot_force_replan_n: float = 10.0  # N change of that force that triggers an early re-solve
    # N: cap on the manipulating foot's impedance force. Measured: pressing a 30 kg box that does not move,
    # 5 cm of overshoot gives ~33 N, 10 cm ~55 N, and 55 N tipped the three-leg stance in PyBullet.
    max_push_force: float = 40.0
    on_mpc_failure: str = "fallback"  # "fallback": last good forces, then the stand QP; "raise": MPCError
    max_plan_reuse: int = 2  # re-solve periods a last good plan may be reused after failures
    estimator: str = "ground_truth"  # or "kalman"
    foot_radius: float = 0.02  # m: foot centre height when standing on the ground

    def __post_init__(self):
        if self.on_mpc_failure not in ("fallback", "raise"):
            raise ValueError(f"on_mpc_failure must be 'fallback' or 'raise', got {self.on_mpc_failure!r}")
        if self.estimator not in ("ground_truth", "kalman"):
            raise ValueError(f"unknown estimator {self.estimator!r}")
        if not (0.1 < self.stand_height < 0.5):
            raise ValueError(f"stand_height {self.stand_height} m is outside the leg's range")
        if not (np.isfinite(self.reach_crouch) and 0.0 <= self.reach_crouch <= 0.5 * self.stand_height):
            raise ValueError(f"reach_crouch {self.reach_crouch} m must be in [0, stand_height / 2]")
        if not (np.isfinite(self.push_reach) and 0.0 <= self.push_reach <= 0.2):
            raise ValueError(f"push_reach {self.push_reach} m must be in [0, 0.2]")


def default_config() -> ControllerConfig:
    """The paper's settings: MPC weights, Kp diag(450), Kd diag(10), forces every 50 steps at 1 kHz."""
    return ControllerConfig()


@dataclasses.dataclass(frozen=True, kw_only=True)
class ControllerEvent:
    """Something the controller reports: kind is done, unreachable, timeout, fell or mpc_fallback."""

    time: float
    kind: str
    command: str
    detail: str = ""


@dataclasses.dataclass
class _Plan:
    forces: np.ndarray  # (horizon, 4, 3)
    start_time: float
    schedule: np.ndarray  # (horizon, 4)
    external_force: np.ndarray | None = None  # (3,) world force the plan braced against

    def __post_init__(self):
        # Byte keys make the per-step "does the plan still match the contact set" check cheap.
        self.schedule_keys = [row.tobytes() for row in np.asarray(self.schedule, dtype=bool)]


def _approach_points_world(state: RobotState, contact_b: np.ndarray, motion_b: np.ndarray | None,
                           precontact_offset: float) -> list[np.ndarray]:
    """World points the foot must reach for a contact (3,) and motion (3,) given in the base frame of `state`:
    the pre-contact point (precontact_offset m back along the motion) and the contact; the contact alone
    when motion_b is None (lift_leg)."""
    contact_w = state.base_pos + state.rotation @ contact_b
    if motion_b is None:
        return [contact_w]
    motion_w = state.rotation @ motion_b
    precontact_w = contact_w - precontact_offset * motion_w / np.linalg.norm(motion_w)
    return [precontact_w, contact_w]


def _reach_points_world(state: RobotState, contact_b: np.ndarray, motion_b: np.ndarray | None,
                        config: ControllerConfig) -> list[np.ndarray]:
    """World points the reach test asks the foot to reach: `_approach_points_world`'s and, with
    config.push_reach > 0 and a motion, the point min(push_reach, |motion|) past the contact along the motion."""
    points = _approach_points_world(state, contact_b, motion_b, config.precontact_offset)
    if motion_b is None or config.push_reach <= 0.0:
        return points
    return [*points, _push_reach_point(points[-1], state.rotation @ motion_b, config.push_reach)]


def _push_reach_point(contact: np.ndarray, motion: np.ndarray, push_reach: float) -> np.ndarray:
    """The point min(push_reach, |motion|) (m) past `contact` (3,) along `motion` (3,), both in one frame."""
    length = float(np.linalg.norm(motion))
    return contact + min(push_reach, length) / length * motion


def clearing_path(start: np.ndarray, end: np.ndarray, contact: np.ndarray, clearance: float) -> list[np.ndarray]:
    """Returns the points (each (3,), the frame of the inputs, z up, m) a foot moving from `start` to `end` goes
    through, `end` last, so that it stays at least `clearance` m above `contact` until it is over `end`: just
    [end] when `start` is already that high or clearance is 0; else `start` raised to that height, the point at
    that height above `end` (when `end` is lower) and `end`."""
    if clearance <= 0.0:
        return [np.asarray(end, dtype=np.float64)]
    height = float(contact[2]) + clearance
    if start[2] >= height:
        return [np.asarray(end, dtype=np.float64)]
    points = [np.array([start[0], start[1], height])]
    if end[2] < height:
        points.append(np.array([end[0], end[1], height]))
    points.append(np.asarray(end, dtype=np.float64))
    return points


def approach_push_segments(lift: np.ndarray, vias: list[np.ndarray], precontact: np.ndarray,
                           push_path: list[np.ndarray], config: ControllerConfig) -> list[Segment]:
    """Returns the foot-path segments of a manipulation from the lifted foot to the end of its push hold:
    approach from `lift` through `vias` to `precontact`, touch onto `push_path[0]` (the contact), push along
    `push_path` at the configured constant speed, and hold at its end. All points (3,) m in one frame; the FSM
    and LegImpedanceExecutor both plan with it, so the two fidelities move the foot the same way."""
    segments = [Segment(start=a, end=b, duration=approach_move_time(a, b, config), label="approach")
                for a, b in zip([lift, *vias], [*vias, precontact], strict=True)]
    segments.append(Segment(start=precontact, end=push_path[0], duration=config.touch_time, label="touch"))
    for a, b in zip(push_path[:-1], push_path[1:], strict=True):
        length = float(np.linalg.norm(b - a))
        if length > 1e-6:
            segments.append(Segment(start=a, end=b, duration=length / config.push_speed, profile="linear",
                                    label="push"))
    segments.append(Segment(start=push_path[-1], end=push_path[-1], duration=config.push_hold_time, label="hold"))
    return segments


def approach_move_time(a: np.ndarray, b: np.ndarray, config: ControllerConfig) -> float:
    """Returns the duration (s) of a free foot move from `a` to `b` (3,) m: at the approach speed, at least 0.3 s."""
    return max(0.3, float(np.linalg.norm(b - a)) / config.approach_speed)


def crouch_levels(config: ControllerConfig) -> tuple[float, ...]:
    """Returns the trunk drops (m) a COM shift tries, in order: 0, then half and all of config.reach_crouch."""
    if config.reach_crouch <= 0.0:
        return (0.0,)
    return (0.0, 0.5 * config.reach_crouch, float(config.reach_crouch))


def _crouched_com_shift(model: RobotModel, config: ControllerConfig, state: RobotState, leg: str,
                        drop: float) -> COMShiftPose:
    """The COM-shifted pose for lifting `leg` from `state`, the trunk lowered by `drop` (m); UnreachableError if
    infeasible."""
    return model.com_shift_pose(leg, state.base_pos, state.base_quat, state.q, margin=config.com_shift_margin,
                                base_height=float(state.base_pos[2]) - drop if drop > 0.0 else None)


def _crouch_poses(model: RobotModel, config: ControllerConfig, state: RobotState, leg: str, *,
                  strict: bool = False):
    """Yields (level index, drop (m), COM-shifted pose, its yaw rotation (3, 3)) for each level of
    `crouch_levels(config)` whose COM shift for lifting `leg` from `state` is feasible, in order. When the level
    one is infeasible: nothing, or its UnreachableError where `strict`. Each pose is computed only when asked for."""
    for row, drop in enumerate(crouch_levels(config)):
        try:
            pose = _crouched_com_shift(model, config, state, leg, drop)
        except UnreachableError:
            if drop == 0.0:
                if strict:
                    raise
                return
            continue
        yield row, drop, pose, yaw_matrix(quat_to_rpy(pose.base_quat)[2])


def _first_missed(model: RobotModel, leg: str, pose: COMShiftPose, rot_s: np.ndarray, points_w: list[np.ndarray]):
    """Returns (point, IK result) for the first of `points_w` (world, m) that `leg` cannot reach from `pose`, whose
    yaw rotation is `rot_s` (3, 3), or None when it reaches them all."""
    for p in points_w:
        res = model.inverse_kinematics(leg, rot_s.T @ (p - pose.base_pos), q_init=pose.q)
        if not res.success:
            return p, res
    return None


def manipulation_pose(model: RobotModel, config: ControllerConfig, state: RobotState, leg: str,
                      contact_b: np.ndarray, motion_b: np.ndarray | None) -> tuple[COMShiftPose, float]:
    """Returns (pose, drop): the COM-shifted trunk pose a manipulation of `leg` runs from, and how far (m) it is
    lowered below the stand. The level pose when the leg reaches the pre-contact and contact points (and the
    config.push_reach point past the contact) from it; else the first crouch of `crouch_levels(config)` that does (a
    crouch whose COM shift is infeasible is skipped). Raises UnreachableError saying how far short the leg is (from
    the deepest crouch tried) when none does, or when the level COM shift itself is infeasible.

    contact_b, motion_b: (3,) m, base frame of `state`; motion_b None for a lift_leg target (contact alone).
    """
    approach = _reach_points_world(state, contact_b, motion_b, config)
    shortfall = ""
    for _, drop, pose, rot_s in _crouch_poses(model, config, state, leg, strict=True):
        missed = _first_missed(model, leg, pose, rot_s, approach)
        if missed is None:
            return pose, drop
        point, res = missed
        crouched = f" (trunk lowered {drop * 100:.1f} cm)" if drop > 0.0 else ""
        shortfall = (f"{leg} cannot reach {np.round(point, 3).tolist()} (world) after the COM shift{crouched}: "
                     f"{res.error * 100:.1f} cm short")
    raise UnreachableError(shortfall)


def reachable_contacts(model: RobotModel, config: ControllerConfig, state: RobotState, leg: str,
                       contacts_base: np.ndarray, motions_base: np.ndarray) -> np.ndarray:
    """Returns (K,) bool: whether `manipulate(leg, contacts_base[k], motions_base[k])` from the four-leg stand
    `state` would pass its reachability check (the COM shift is feasible, and the leg reaches the pre-contact
    and contact points, and the config.push_reach point past the contact, from the COM-shifted trunk pose,
    crouched if config.reach_crouch allows). The same test
    the FSM runs (`manipulation_pose`), without side effects.

    contacts_base, motions_base: (K, 3) m, base frame of `state`; motions must be non-zero.
    """
    contacts = np.asarray(contacts_base, dtype=np.float64)
    motions = np.asarray(motions_base, dtype=np.float64)
    if contacts.ndim != 2 or contacts.shape[1] != 3 or motions.shape != contacts.shape:
        raise ValueError(f"contacts_base and motions_base must both be (K, 3), got {contacts.shape} and "
                         f"{motions.shape}")
    if not (np.all(np.isfinite(contacts)) and np.all(np.isfinite(motions))):
        raise ValueError("contacts_base and motions_base must be finite")
    if np.any(np.linalg.norm(motions, axis=1) < 1e-6):
        raise ValueError("every motion must be non-zero")
    if leg not in MANIPULATION_LEGS:
        raise ValueError(f"manipulation leg must be one of {MANIPULATION_LEGS}, got {leg!r}")
    reachable = np.zeros(len(contacts), dtype=bool)
    if len(contacts) == 0:
        return reachable
    # manipulation_pose's test, batched: one COM shift per crouch level serves every contact still out.
    for _, _, pose, rot_s in _crouch_poses(model, config, state, leg):
        for k in np.flatnonzero(~reachable):
            approach = _reach_points_world(state, contacts[k], motions[k], config)
            reachable[k] = _first_missed(model, leg, pose, rot_s, approach) is None
        if reachable.all():
            break
    return reachable


def reachable_points_by_crouch(model: RobotModel, config: ControllerConfig, state: RobotState, leg: str,
                               points_base: np.ndarray) -> np.ndarray:
    """Returns (C, K) bool: whether `leg` reaches each of `points_base` (K, 3) (m, base frame of the four-leg stand
    `state`) from the COM-shifted trunk pose of each crouch level of `crouch_levels(config)` (C of them; a row is
    all False where that level's COM shift is infeasible, every row when the level one is, as in
    `reachable_contacts`).

    The leg's workspace after the COM shift, per crouch: a contact with its motion passes `reachable_contacts` iff,
    at some level, both its pre-contact point and the contact are reached. Tabulating this on a grid gives a reach
    test that needs no robot state at query time.
    """
    points = np.asarray(points_base, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points_base must be (K, 3), got {points.shape}")
    if not np.all(np.isfinite(points)):
        raise ValueError("points_base must be finite")
    if leg not in MANIPULATION_LEGS:
        raise ValueError(f"manipulation leg must be one of {MANIPULATION_LEGS}, got {leg!r}")
    reached = np.zeros((len(crouch_levels(config)), len(points)), dtype=bool)
    points_w = state.base_pos + points @ state.rotation.T
    for row, _, pose, rot_s in _crouch_poses(model, config, state, leg):
        for k, p in enumerate(points_w):
            reached[row, k] = _first_missed(model, leg, pose, rot_s, [p]) is None
    return reached


class LocoManipController:
    """The FSM controller. Commands: stand(), manipulate(), lift_leg(), walk_to(); call step() every tick."""

    def __init__(self, model: RobotModel, config: ControllerConfig | None = None):
        self.model = model
        self.config = config or default_config()
        cfg = self.config
        self._stand_q = np.tile([0.0, 0.9, -1.8], 4)
        # Nominal foot positions (base frame, xy; z = 0) for the footholds: the standing pose's feet.
        self._nominal_feet_b = model.foot_positions_base(self._stand_q) * np.array([1.0, 1.0, 0.0])
        self.mpc = ConvexMPC(model.mass, model.centroidal_inertia(self._stand_q), cfg.mpc)
        self.estimator = make_estimator(cfg.estimator, model, cfg.dt)
        self._events: deque[ControllerEvent] = deque()
        self._event_log: list[ControllerEvent] = []
        self.solve_times_ms: list[float] = []
        self.reset()
        self._warm_up_kernels()

    @property
    def config(self) -> ControllerConfig:
        """Returns the controller settings."""
        return self._config

    @config.setter
    def config(self, config: ControllerConfig) -> None:
        """Replaces the settings between commands (e.g. another approach, crouch or stiffness for one push). The
        period, the MPC and the estimator stay those the controller was built with: changing them raises."""
        if not isinstance(config, ControllerConfig):
            raise TypeError(f"config must be a legctl.ControllerConfig, got {type(config).__name__}")
        old = getattr(self, "_config", None)
        if old is not None and (config.dt, config.mpc, config.estimator) != (old.dt, old.mpc, old.estimator):
            raise ValueError("a controller's dt, mpc and estimator settings are fixed at construction; build a new "
                             "LocoManipController to change them")
        self._config = config
        # Per-tick values, derived once per config rather than at every tick
        self._stance_kd = np.broadcast_to(np.asarray(config.stance_kd, dtype=np.float64), (3,)).copy()
        self._max_push_force = float(config.max_push_force)
        self._cos_fall_tilt = float(np.cos(config.fall_tilt))
        self._manip_gains = (config.gains.kp_array, config.gains.kd_array)
        self._swing_gains = (config.swing_gains.kp_array, config.swing_gains.kd_array)

    # --- public API -----------------------------------------------------------------------------------
    def reset(self) -> None:
        """Back to QP Stand with no command; forgets plans and events."""
        self._fsm = "qp_stand"
        self._phase = ""
        self._phase_start = 0.0
        self._state_start = 0.0
        self._command = "stand"
        self._pending: list[tuple] = []
        self._height = self.config.stand_height
        self._crouch = 0.0  # m the trunk is lowered for the current manipulation
        self._com_ref = None  # (3,) world
        self._com_from = None
        self._com_to = None
        self._com_move_time = 0.0
        self._yaw_ref = None
        self._vel_ref = np.zeros(3)
        self._com_vel_ref = np.zeros(3)
        self._yaw_rate_ref = 0.0
        self._stance = np.ones(4, bool)
        self._manip_leg: str | None = None
        self._manip_contact: np.ndarray | None = None  # world contact of the current manipulation (None: lift_leg)
        self._foot_traj: FootTrajectory | None = None
        self._hold_targets: deque = deque()
        self._holding = False
        self._walk_target = None
        self._gait: GaitSchedule | None = None
        self._swing_start = [None] * 4
        self._stopping = False
        self._plan: _Plan | None = None
        self._last_good: _Plan | None = None
        self._failures = 0
        self._steps = 0
        self._time = 0.0
        self._last_state: RobotState | None = None
        self._events.clear()
        self._event_log.clear()
        self.solve_times_ms.clear()
        self._foot_des_world = np.full((4, 3), np.nan)
        self._foot_vel_des_world = np.zeros((4, 3))
        self._foot_reaction = None
        self._manipulation_force = np.zeros(3)
        self.estimator.reset()

    @property
    def fsm_state(self) -> str:
        """Current FSM state: one of FSM_STATES."""
        return self._fsm

    @property
    def phase(self) -> str:
        """Sub-phase inside the current FSM state (e.g. lift, approach, touch, push, retract, hold)."""
        return self._phase

    @property
    def events(self) -> tuple[ControllerEvent, ...]:
        """All events since the last reset, oldest first."""
        return tuple(self._event_log)

    def poll_event(self) -> ControllerEvent | None:
        """The oldest unread event, or None."""
        return self._events.popleft() if self._events else None

    @property
    def busy(self) -> bool:
        """Whether a command is still being executed."""
        return self._fsm not in ("qp_stand", "fallen") or bool(self._pending)

    @property
    def foot_targets_world(self) -> np.ndarray:
        """(4,3) desired world positions of impedance-controlled feet at the last step (NaN for stance)."""
        return self._foot_des_world.copy()

    @property
    def manipulation_force(self) -> np.ndarray:
        """(3,) Cartesian impedance force the manipulating foot applied at the last step (world, N)."""
        return self._manipulation_force.copy()

    @property
    def velocity_command(self) -> tuple[float, float, float]:
        """(vx, vy, yaw_rate) the walking state currently commands (world frame, m/s and rad/s)."""
        return float(self._vel_ref[0]), float(self._vel_ref[1]), float(self._yaw_rate_ref)

    @property
    def com_reference(self) -> np.ndarray | None:
        """(3,) CoM position the MPC tracks now (world, m), None before the first step."""
        return None if self._com_ref is None else self._com_ref.copy()

    @property
    def crouch(self) -> float:
        """Returns how far (m) the last manipulation's COM shift lowered the trunk (0: level at the stand)."""
        return self._crouch

    @property
    def manipulating_leg(self) -> str | None:
        """The leg under impedance control in manipulation, if any."""
        return self._manip_leg

    def stand(self, height: float | None = None) -> None:
        """Stand on four legs (QP Stand) at height (m, trunk above ground; default from the config).

        A lifted leg is first put down through Post-Act COM Shift."""
        if height is not None and not (0.1 < height < 0.5 and np.isfinite(height)):
            raise ValueError(f"stand height must be in (0.1, 0.5) m, got {height}")
        self._check_not_fallen("stand")
        self._height = self.config.stand_height if height is None else float(height)
        self._pending.clear()
        if self._fsm == "manipulation":
            self._start_retract()
        elif self._fsm == "walking":
            self._stopping = True
            self._walk_target = None
        elif self._fsm == "qp_stand":
            self._command = "stand"
            self._emit("done", "stand", "standing")

    def manipulate(self, leg: str, contact_point_base: np.ndarray, motion_base: np.ndarray) -> bool:
        """Move leg (FL or FR) to 4 cm before contact_point_base (3,) along motion_base (3,), touch, push by
        motion_base (m, base frame when the primitive starts: at the call when standing; a command queued
        behind a running one uses the trunk pose at its start). A motion beyond the reachable workspace is
        clamped to it; a motion into an object sets the contact force (Kp x overshoot), as in HACMan.

        Returns False (and reports an `unreachable` event, staying in QP Stand) when the contact point or the
        pre-contact point is out of the leg's reach after the COM shift."""
        contact, motion = self._check_manipulation_args(leg, contact_point_base, motion_base)
        state = self._require_state("manipulate")
        if self._fsm != "qp_stand":
            self._pending.append(("manipulate", leg, contact, motion))
            return True
        return self._begin_manipulation(state, leg, contact, motion)

    def lift_leg(self, leg: str, foot_target_base: np.ndarray) -> bool:
        """COM shift, lift leg (FL or FR) and hold its foot at foot_target_base (3,) (m, base frame when the
        command starts, as for manipulate) until the next lift_leg (moves it) or stand() (puts it down).
        False + `unreachable` event if the target is out of reach."""
        contact, _ = self._check_manipulation_args(leg, foot_target_base, np.array([0.0, 0.0, 1e-3]))
        state = self._require_state("lift_leg")
        if self._fsm == "manipulation" and self._manip_leg == leg and self._holding:
            return self._queue_hold_target(state, contact)
        if self._fsm != "qp_stand":
            self._pending.append(("lift_leg", leg, contact))
            return True
        return self._begin_manipulation(state, leg, contact, None)

    def walk_to(self, x: float, y: float, yaw: float) -> None:
        """Trot to the world pose (x, y, yaw) (m, m, rad), then stand; reports `done` when there."""
        if not all(np.isfinite([x, y, yaw])):
            raise ValueError(f"walk target must be finite, got {(x, y, yaw)}")
        self._check_not_fallen("walk_to")
        target = (float(x), float(y), float(yaw))
        if self._fsm == "qp_stand":
            self._begin_walk(target)
        elif self._fsm == "walking":
            # A new target while trotting: the gait goes on; the timeout and the progress watch start again.
            self._walk_target = target
            self._stopping = False
            self._walk_started = self._time
            self._walk_best = (math.inf, self._time)
            self._walk_stop_detail = ""
        else:
            self._pending.append(("walk_to", *target))

    # --- main loop ------------------------------------------------------------------------------------
    def step(self, state: RobotState) -> np.ndarray:
        """Joint torques (12,) for this control tick, clipped to the torque limits."""
        if not isinstance(state, RobotState):
            raise TypeError(f"step() needs a legctl.RobotState, got {type(state).__name__}")
        est = self.estimator.update(state)
        self._last_state = est
        self._time = est.time
        cfg = self.config
        if self._fsm == "fallen":
            return clip_torques(-cfg.limp_damping * est.dq, self.model.torque_limits)
        if self._fallen(est):
            self._fsm = "fallen"
            self._phase = ""
            self._emit("fell", self._command, f"tilt or height beyond limits at t={est.time:.3f}")
            return clip_torques(-cfg.limp_damping * est.dq, self.model.torque_limits)
        rot = est.rotation
        kin = self.model.kinematics(est.q, est.dq, gravity_base=-GRAVITY * rot[2])
        feet_w = est.base_pos + kin.foot_pos @ rot.T
        com_w = est.base_pos + rot @ kin.com
        if self._com_ref is None:
            self._init_references(est, com_w, kin)
        self._update_fsm(est, kin, feet_w, com_w)
        forces = self._stance_forces(est, kin, feet_w, com_w)
        body_vel_ref = self._vel_ref if self._fsm == "walking" else self._com_vel_ref
        manipulating = self._fsm == "manipulation"
        foot_des, foot_vel_des = self._foot_des_world, self._foot_vel_des_world
        foot_des[:] = np.nan
        foot_vel_des[:] = 0.0
        for leg in range(4):
            if not self._stance[leg]:
                foot_des[leg], foot_vel_des[leg] = self._foot_reference(leg, est, feet_w)
        kp, kd = self._manip_gains if manipulating else self._swing_gains
        # Stance legs: MPC force feed-forward plus Cartesian damping of the foot relative to the trunk at the
        # control rate (the forces themselves only change every solve_every steps). Free legs: impedance. A
        # blocked push grows the force with the overshoot (HACMan); it is capped at what three stance legs can
        # brace against.
        tau, free_forces = whole_body_torques(
            kin.jacobians, kin.foot_pos, kin.foot_vel, kin.gravity_torques, rot, self._stance, forces, body_vel_ref,
            self._stance_kd, foot_des, foot_vel_des, est.base_pos, est.base_lin_vel, est.base_ang_vel_world, kp, kd,
            self._max_push_force if manipulating else math.inf, est.q, est.dq, self.model.joint_lower,
            self.model.joint_upper, self.model.torque_limits)
        if manipulating and self._manip_leg is not None:
            leg = self.model.leg_index(self._manip_leg)
            if not self._stance[leg]:
                self._manipulation_force = rot @ free_forces[leg]
                # What the foot pushes on pushes back: -force on the trunk, at the foot (for the next MPC solve).
                self._foot_reaction = (-self._manipulation_force, feet_w[leg] - com_w)
        self._steps += 1
        return tau

    def _warm_up_kernels(self) -> None:
        # The first call loads (or compiles) the compiled torque kernel: pay for it here, not at the first tick.
        kin = self.model.kinematics(self._stand_q)
        zeros = np.zeros((4, 3))
        whole_body_torques(kin.jacobians, kin.foot_pos, kin.foot_vel, kin.gravity_torques, np.eye(3),
                           np.ones(4, dtype=bool), zeros, np.zeros(3), self._stance_kd, zeros, zeros, np.zeros(3),
                           np.zeros(3), np.zeros(3), *self._swing_gains, math.inf, self._stand_q, np.zeros(12),
                           self.model.joint_lower, self.model.joint_upper, self.model.torque_limits)

    # --- internals: events and checks -----------------------------------------------------------------
    def _emit(self, kind: str, command: str, detail: str = "") -> None:
        event = ControllerEvent(time=self._time, kind=kind, command=command, detail=detail)
        self._events.append(event)
        self._event_log.append(event)

    def _check_not_fallen(self, command: str) -> None:
        if self._fsm == "fallen":
            raise RuntimeError(f"{command}(): the robot has fallen; reset the controller first")

    def _require_state(self, command: str) -> RobotState:
        self._check_not_fallen(command)
        if self._last_state is None:
            raise RuntimeError(f"{command}(): call step() at least once first (the controller needs a state)")
        return self._last_state

    def _check_manipulation_args(self, leg, point, motion) -> tuple[np.ndarray, np.ndarray]:
        if leg not in MANIPULATION_LEGS:
            raise ValueError(f"manipulation leg must be one of {MANIPULATION_LEGS}, got {leg!r}")
        point = np.asarray(point, dtype=np.float64)
        motion = np.asarray(motion, dtype=np.float64)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise ValueError(f"contact point must be a finite (3,) vector in the base frame, got {point}")
        if motion.shape != (3,) or not np.all(np.isfinite(motion)):
            raise ValueError(f"motion must be a finite (3,) vector in the base frame, got {motion}")
        if np.linalg.norm(motion) < 1e-6:
            raise ValueError("motion vector must be non-zero (it sets the approach direction)")
        return point, motion

    def _fallen(self, est: RobotState) -> bool:
        # tilt = angle between trunk z and world z: cos(tilt) = R[2, 2]
        return bool(est.rotation[2, 2] < self._cos_fall_tilt or est.base_pos[2] < self.config.fall_height)

    # --- internals: references ------------------------------------------------------------------------
    def _init_references(self, est: RobotState, com_w: np.ndarray, kin) -> None:
        yaw = est.rpy[2]
        self._yaw_ref = yaw
        self._com_ref = np.array([com_w[0], com_w[1], self._height + kin.com[2]])
        self._com_from = self._com_ref.copy()
        self._com_to = self._com_ref.copy()
        self._com_move_time = 0.0
        self._state_start = est.time

    def _move_com(self, target: np.ndarray, duration: float) -> None:
        self._com_from = self._com_ref.copy()
        self._com_to = np.asarray(target, dtype=np.float64).copy()
        self._com_move_start = self._time
        self._com_move_time = max(duration, 1e-3)

    def _com_reference(self) -> tuple[np.ndarray, np.ndarray]:
        if self._com_move_time <= 0:
            self._com_vel_ref = np.zeros(3)
            return self._com_ref, np.zeros(3)
        s = (self._time - self._com_move_start) / self._com_move_time
        pos, vel = min_jerk(self._com_from, self._com_to, s, self._com_move_time)
        if s >= 1.0:
            self._com_move_time = 0.0
            pos, vel = self._com_to.copy(), np.zeros(3)
        self._com_ref = pos
        self._com_vel_ref = vel
        return pos, vel

    def _stand_com_target(self, kin, feet_w) -> np.ndarray:
        """CoM target for four-leg stance: over the feet centroid (xy) at the commanded trunk height."""
        centre = feet_w.mean(axis=0)
        return np.array([centre[0], centre[1], self._height + kin.com[2]])

    # --- internals: FSM -------------------------------------------------------------------------------
    def _set_state(self, name: str, phase: str = "") -> None:
        self._fsm = name
        self._phase = phase
        self._state_start = self._time
        self._phase_start = self._time

    def _set_phase(self, phase: str) -> None:
        self._phase = phase
        self._phase_start = self._time

    def _begin_manipulation(self, state: RobotState, leg: str, contact_b: np.ndarray,
                            motion_b: np.ndarray | None) -> bool:
        cfg = self.config
        command = "manipulate" if motion_b is not None else "lift_leg"
        try:
            pose, self._crouch = manipulation_pose(self.model, cfg, state, leg, contact_b, motion_b)
        except UnreachableError as err:
            self._emit("unreachable", command, str(err))
            return False
        rot0 = state.rotation
        rot_s = yaw_matrix(quat_to_rpy(pose.base_quat)[2])
        to_shift_base = lambda p: rot_s.T @ (p - pose.base_pos)  # noqa: E731
        from_shift_base = lambda p: pose.base_pos + rot_s @ p  # noqa: E731
        approach = _approach_points_world(state, contact_b, motion_b, cfg.precontact_offset)
        contact_w = approach[-1]
        li = self.model.leg_index(leg)
        feet_w = self.model.foot_positions_world(state.base_pos, state.base_quat, state.q)
        self._manip_leg = leg
        self._manip_home = feet_w[li].copy()
        self._manip_home[2] = min(self._manip_home[2], cfg.foot_radius + 0.005)
        self._manip_command = command
        self._manip_contact = contact_w if motion_b is not None else None
        lift_w = feet_w[li] + np.array([0.0, 0.0, cfg.lift_height])
        segments = [Segment(start=feet_w[li], end=lift_w, duration=cfg.lift_time, label="lift")]
        if motion_b is None:
            target = from_shift_base(self.model.inverse_kinematics(leg, to_shift_base(contact_w),
                                                                   q_init=pose.q).foot_pos)
            segments.append(Segment(start=lift_w, end=target, duration=self._move_time(lift_w, target),
                                    label="place"))
            self._holding = True
        else:
            precontact_w, motion_w = approach[0], rot0 @ motion_b
            # Over a high contact the lifted foot rises further, then descends onto the pre-contact point;
            # via points out of reach are clamped to the workspace, as the push samples are.
            *vias, _ = clearing_path(lift_w, precontact_w, contact_w, cfg.approach_clearance)
            vias = [from_shift_base(self.model.inverse_kinematics(leg, to_shift_base(p), q_init=pose.q).foot_pos)
                    for p in vias]
            # The push: straight line at constant speed, clamped sample by sample to the reachable workspace.
            n_samples = max(2, int(np.ceil(np.linalg.norm(motion_w) / 0.01)))
            path = [contact_w]
            for s in np.linspace(0.0, 1.0, n_samples + 1)[1:]:
                p = contact_w + s * motion_w
                res = self.model.inverse_kinematics(leg, to_shift_base(p), q_init=pose.q)
                path.append(from_shift_base(res.foot_pos) if not res.success else p)
            segments += approach_push_segments(lift_w, vias, precontact_w, path, cfg)
            self._holding = False
        self._pending_segments = segments
        self._shift_pose = pose
        self._set_state("com_shift")
        self._move_com(pose.com, cfg.com_shift_time)
        self._command = command
        return True

    def _move_time(self, a: np.ndarray, b: np.ndarray) -> float:
        return approach_move_time(a, b, self.config)

    def _queue_hold_target(self, state: RobotState, target_b: np.ndarray) -> bool:
        leg = self._manip_leg
        target_w = state.base_pos + state.rotation @ target_b
        rot = state.rotation
        res = self.model.inverse_kinematics(leg, rot.T @ (target_w - state.base_pos), q_init=state.q)
        if not res.success:
            self._emit("unreachable", "lift_leg", f"{leg} cannot reach {np.round(target_b, 3).tolist()} (base)")
            return False
        now_w, _ = self._foot_traj.sample(self._time)
        self._foot_traj = FootTrajectory([Segment(start=now_w, end=target_w, duration=self._move_time(now_w,
                                                                                                    target_w),
                                                  label="place")], self._time)
        self._set_phase("place")
        return True

    def _start_retract(self) -> None:
        cfg = self.config
        now_w, _ = self._foot_traj.sample(self._time) if self._foot_traj else (self._manip_home, None)
        above_home = self._manip_home + np.array([0.0, 0.0, cfg.lift_height])
        back = now_w + np.array([0.0, 0.0, 0.03])
        if self._foot_traj is not None and self._foot_traj.segments[0].label == "lift":
            # Step back out of the object along the approach before travelling home.
            first_touch = [s for s in self._foot_traj.segments if s.label == "touch"]
            if first_touch:
                direction = first_touch[0].end - first_touch[0].start
                direction = direction / max(np.linalg.norm(direction), 1e-9)
                back = now_w - cfg.precontact_offset * direction + np.array([0.0, 0.0, 0.03])
        segments = [Segment(start=now_w, end=back, duration=cfg.retract_time / 2, label="retract")]
        start = back
        # Home over the object as the approach came: at the approach height until over the lifted point.
        clearance = cfg.approach_clearance if self._manip_contact is not None else 0.0
        for p in clearing_path(back, above_home, self._manip_contact, clearance):
            segments.append(Segment(start=start, end=p, duration=self._move_time(start, p), label="return"))
            start = p
        segments.append(Segment(start=above_home, end=self._manip_home, duration=cfg.lift_time, label="lower"))
        self._foot_traj = FootTrajectory(segments, self._time)
        self._set_state("manipulation", "retract")

    def _begin_walk(self, target) -> None:
        self._walk_target = target
        self._stopping = False
        # Start the gait on a force-update boundary so that gait switches and QP blocks line up.
        self._gait = None
        self._set_state("walking", "start")
        self._command = "walk_to"
        self._walk_started = self._time
        self._walk_best = (math.inf, self._time)  # closest distance so far and when it was reached
        self._walk_stop_detail = ""

    def _update_fsm(self, est: RobotState, kin, feet_w, com_w) -> None:
        cfg = self.config
        t = est.time
        if self._fsm == "qp_stand":
            self._stance[:] = True
            if self._pending:
                command = self._pending.pop(0)
                if command[0] == "manipulate":
                    self._begin_manipulation(est, *command[1:])
                elif command[0] == "lift_leg":
                    self._begin_manipulation(est, command[1], command[2], None)
                elif command[0] == "walk_to":
                    self._begin_walk(command[1:])
            elif abs(self._com_to[2] - (self._height + kin.com[2])) > 1e-4 and self._com_move_time == 0.0:
                target = self._com_ref.copy()
                target[2] = self._height + kin.com[2]
                self._move_com(target, 0.5)
        elif self._fsm == "com_shift":
            self._stance[:] = True
            if t - self._state_start >= cfg.com_shift_time and np.linalg.norm((com_w - self._com_to)[:2]) < 0.015:
                self._stance[self.model.leg_index(self._manip_leg)] = False
                self._foot_traj = FootTrajectory(self._pending_segments, t)
                self._set_state("manipulation", "lift")
                self._plan = None  # contact set changed: re-solve now
            elif t - self._state_start > cfg.com_shift_time + 2.0:
                self._emit("timeout", self._command, "COM shift did not converge")
                self._manip_leg = None
                self._set_state("qp_stand")
        elif self._fsm == "manipulation":
            li = self.model.leg_index(self._manip_leg)
            self._stance[:] = True
            self._stance[li] = False
            label = self._foot_traj.segment_at(t).label
            if self._phase != "retract":
                if not self._foot_traj.finished(t):
                    self._phase = label
                elif self._holding:
                    self._phase = "hold"
                else:
                    self._start_retract()
                if t - self._state_start > cfg.manipulation_timeout and not self._holding:
                    self._emit("timeout", self._command, "manipulation exceeded its time limit")
                    self._start_retract()
            elif self._foot_traj.finished(t):
                # Foot back on the ground: Post-Act COM Shift to the four-foot centre.
                self._stance[:] = True
                self._foot_traj = None
                self._foot_reaction = None
                self._set_state("post_com_shift")
                self._plan = None
                self._move_com(self._stand_com_target(kin, feet_w), cfg.com_shift_time)
        elif self._fsm == "post_com_shift":
            self._stance[:] = True
            if t - self._state_start >= cfg.com_shift_time + cfg.settle_time:
                finished = self._manip_command if self._manip_leg else self._command
                self._manip_leg = None
                self._set_state("qp_stand")
                self._emit("done", finished, "manipulation finished, standing on four legs")
                self._command = "stand"
        elif self._fsm == "walking":
            self._update_walk(est, kin, feet_w, com_w)

    def _update_walk(self, est: RobotState, kin, feet_w, com_w) -> None:
        cfg = self.config
        t = est.time
        if self._gait is None:
            self._stance[:] = True
            if self._steps % cfg.mpc.solve_every == 0:
                self._gait = GaitSchedule(cfg.gait, start_time=t)
                self._swing_start = [None] * 4
                self._plan = None
            return
        yaw = float(est.rpy[2])
        if self._walk_target is not None:
            tx, ty, tyaw = self._walk_target
            ex, ey = tx - float(est.base_pos[0]), ty - float(est.base_pos[1])
            yaw_error = wrap_angle(tyaw - yaw)
            dist = math.hypot(ex, ey)
            speed = min(cfg.walk_speed, cfg.walk_position_gain * dist)
            self._vel_ref = np.array([ex / dist * speed, ey / dist * speed, 0.0]) if dist > 1e-6 else np.zeros(3)
            self._yaw_rate_ref = min(max(cfg.walk_yaw_gain * yaw_error, -cfg.walk_yaw_rate), cfg.walk_yaw_rate)
            if dist < self._walk_best[0] - cfg.walk_stall_progress:
                self._walk_best = (dist, t)
            if not self._stopping:
                if dist < cfg.walk_position_tolerance and abs(yaw_error) < cfg.walk_yaw_tolerance:
                    self._stopping = True
                    self._walk_stop_detail = "reached the walk target"
                elif (dist < cfg.walk_stall_distance and abs(yaw_error) < 2.0 * cfg.walk_yaw_tolerance
                      and t - self._walk_best[1] > cfg.walk_stall_time):
                    self._stopping = True
                    self._walk_stop_detail = (f"stopped {dist:.3f} m / {abs(yaw_error):.3f} rad from the walk "
                                              f"target (no closer in {cfg.walk_stall_time:.1f} s)")
            if t - self._walk_started > cfg.walk_timeout:
                self._emit("timeout", "walk_to", f"target not reached after {cfg.walk_timeout} s")
                self._stopping = True
                self._walk_target = None
        else:
            self._vel_ref = np.zeros(3)
            self._yaw_rate_ref = 0.0
        if self._stopping:
            self._vel_ref = np.zeros(3)
            self._yaw_rate_ref = 0.0
        contact, self._swing_progress = self._gait.contact_and_swing_progress(t)
        self._yaw_rot = yaw_matrix(yaw)
        # Stop only at a half-cycle boundary, when all feet are down together.
        half_period = cfg.gait.period / 2.0
        phase_in_half = (t - self._gait.start_time) % half_period
        # Round-off puts about half of the half-cycle boundaries just below a multiple of the half period:
        # measure the distance to the nearest boundary on either side, or the stop is missed.
        at_boundary = min(phase_in_half, half_period - phase_in_half) < cfg.dt * 0.5
        if self._stopping and at_boundary and t > self._gait.start_time + cfg.dt:
            self._gait = None
            self._stance[:] = True
            self._plan = None
            self._set_state("qp_stand")
            target = np.array([com_w[0], com_w[1], self._height + kin.com[2]])
            self._com_ref = target.copy()
            self._move_com(target, 0.3)
            self._yaw_ref = yaw
            self._vel_ref = np.zeros(3)
            self._yaw_rate_ref = 0.0
            if self._walk_target is not None:
                self._emit("done", "walk_to", self._walk_stop_detail or "reached the walk target")
            self._walk_target = None
            self._command = "stand"
            return
        for leg in range(4):
            if not contact[leg] and self._stance[leg]:
                self._swing_start[leg] = feet_w[leg].copy()  # lift-off
        self._stance = contact.copy()
        self._com_ref = np.array([com_w[0], com_w[1], self._height + kin.com[2]])
        self._yaw_ref = yaw

    def _foot_reference(self, leg: int, est: RobotState, feet_w) -> tuple[np.ndarray, np.ndarray]:
        cfg = self.config
        t = est.time
        if self._fsm == "manipulation":
            return self._foot_traj.sample(t)
        # Walking swing leg: Bezier from lift-off to the Raibert foothold, centred on the leg's nominal standing
        # foot position (below the hip, offset by the hip-thigh spacing) rotated with the trunk's yaw.
        gait = self._gait
        start = self._swing_start[leg] if self._swing_start[leg] is not None else feet_w[leg]
        s = float(self._swing_progress[leg])
        swing_left = (1.0 - s) * gait.swing_duration
        hip_w = est.base_pos + self._yaw_rot @ self._nominal_feet_b[leg]
        foothold = raibert_foothold(hip_w, est.base_pos, est.base_lin_vel, self._vel_ref, self._yaw_rate_ref,
                                    gait.stance_duration, swing_left, cfg.gait.raibert_gain,
                                    ground_height=start[2])
        return bezier_swing(start, foothold, cfg.gait.swing_height, s, gait.swing_duration)

    # --- internals: forces ----------------------------------------------------------------------------
    def _schedule(self, t0: float) -> np.ndarray:
        cfg = self.config.mpc
        if self._fsm == "walking" and self._gait is not None:
            return self._gait.horizon(t0, cfg.horizon, cfg.dt)
        return np.tile(self._stance, (cfg.horizon, 1))

    def _stance_forces(self, est: RobotState, kin, feet_w, com_w) -> np.ndarray:
        mpc_cfg = self.config.mpc
        t = est.time
        stance = self._stance
        need = self._plan is None or self._steps % mpc_cfg.solve_every == 0
        if not need:
            index = min(int((t - self._plan.start_time + 1e-9) / mpc_cfg.dt), mpc_cfg.horizon - 1)
            need = self._plan.schedule_keys[index] != stance.tobytes()
        if not need and self._foot_reaction is not None and self.config.compensate_foot_force:
            # The foot force the plan braced against changed a lot (contact made or lost): re-plan now
            # rather than push against a force that is no longer there for up to a whole solve period.
            assumed = self._plan.external_force
            change = self._foot_reaction[0] - (assumed if assumed is not None else 0.0)
            need = float(change @ change) > self.config.foot_force_replan_n ** 2
        if need:
            self._solve(est, kin, feet_w, com_w)
            index = 0
        forces = self._plan.forces[index]
        if not stance.all():
            forces = forces * stance[:, None]
        return forces

    def _mpc_state(self, est: RobotState, kin, com_w) -> np.ndarray:
        rot = est.rotation
        omega_w = rot @ est.base_ang_vel
        com_vel = est.base_lin_vel + cross3(omega_w, rot @ kin.com)
        return np.concatenate([est.rpy, com_w, omega_w, com_vel, [GRAVITY]])

    def _solve(self, est: RobotState, kin, feet_w, com_w) -> None:
        cfg = self.config
        n = cfg.mpc.horizon
        x0 = self._mpc_state(est, kin, com_w)
        com_ref, com_vel_ref = self._com_reference()
        if self._fsm == "walking":
            com_vel_ref = self._vel_ref
        steps = (np.arange(n) + 1.0) * cfg.mpc.dt
        x_ref = np.zeros((n, 13))
        x_ref[:, 2] = x0[2] + np.array([wrap_angle(self._yaw_ref - x0[2])] * n) + self._yaw_rate_ref * steps
        x_ref[:, 3:6] = com_ref + np.outer(steps, com_vel_ref)
        x_ref[:, 8] = self._yaw_rate_ref
        x_ref[:, 9:12] = com_vel_ref
        x_ref[:, 12] = GRAVITY
        schedule = self._schedule(est.time)
        schedule[0] = self._stance  # what is true now wins over the nominal gait
        if not schedule.any(axis=1).all():
            schedule[~schedule.any(axis=1)] = self._stance
        foot_rel = feet_w - com_w
        external = (None, None)
        if cfg.compensate_foot_force and self._fsm == "manipulation" and self._foot_reaction is not None:
            external = self._foot_reaction
        try:
            sol = self.mpc.solve(x0, x_ref, foot_rel, schedule, *external)
            self.solve_times_ms.append(sol.solve_ms)
            self._plan = _Plan(forces=sol.forces, start_time=est.time, schedule=schedule,
                               external_force=None if external[0] is None else external[0].copy())
            self._last_good = self._plan
            self._failures = 0
            return
        except MPCError as err:
            if cfg.on_mpc_failure == "raise":
                raise
            self._failures += 1
            reason = str(err)
        if self._last_good is not None and self._failures <= cfg.max_plan_reuse:
            # Last good forces, shifted to now; feet not in stance now get none.
            forces = np.repeat(self._last_good.forces[:1], n, axis=0).copy()
            forces[:, ~self._stance] = 0.0
            self._plan = _Plan(forces=forces, start_time=est.time, schedule=np.tile(self._stance, (n, 1)))
            self._emit("mpc_fallback", self._command, f"reusing last good forces: {reason}")
            return
        forces = self._stand_qp_forces(est, kin, com_w, com_ref, com_vel_ref, foot_rel)
        self._plan = _Plan(forces=np.repeat(forces[None], n, axis=0), start_time=est.time,
                           schedule=np.tile(self._stance, (n, 1)))
        self._emit("mpc_fallback", self._command, f"static stand QP: {reason}")

    def _stand_qp_forces(self, est, kin, com_w, com_ref, com_vel_ref, foot_rel) -> np.ndarray:
        cfg = self.config
        x0 = self._mpc_state(est, kin, com_w)
        accel = np.asarray(cfg.stand_kp) * (com_ref - com_w) + np.asarray(cfg.stand_kd) * (com_vel_ref - x0[9:12])
        rpy_err = np.array([-x0[0], -x0[1], wrap_angle(self._yaw_ref - x0[2])])
        ang = self.mpc.inertia_body @ (cfg.stand_rot_kp * rpy_err - cfg.stand_rot_kd * x0[6:9])
        sol = solve_stand_qp(self.model.mass, foot_rel, self._stance, accel=accel, angular_accel_term=ang,
                             config=cfg.stand_qp)
        return sol.forces


class LegImpedanceExecutor:
    """Proxy fidelity: only the manipulating leg moves (same impedance gains, limits and foot path as the full
    controller); the other nine joints are held by a joint PD at their current angles. For a trunk held in the
    simulator at the COM-shifted pose; no QP is solved."""

    def __init__(self, model: RobotModel, config: ControllerConfig | None = None, hold_kp: float = 60.0,
                 hold_kd: float = 2.0):
        self.model = model
        self.config = config or default_config()
        self.hold_kp = hold_kp
        self.hold_kd = hold_kd
        self._traj: FootTrajectory | None = None
        self._leg: str | None = None
        self._q_hold: np.ndarray | None = None
        self._time = 0.0
        self._events: deque[ControllerEvent] = deque()
        self._last_state: RobotState | None = None
        self._held_frame: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None  # rotation, position, gravity
        self._reported = False

    @property
    def done(self) -> bool:
        """Whether the current primitive has finished (True when idle)."""
        return self._traj is None or self._traj.finished(self._time)

    @property
    def phase(self) -> str:
        """Label of the foot-path segment active at the last tick (lift, approach, touch, push, hold, retract,
        return, as the FSM's phases), or '' when idle or finished."""
        if self.done:
            return ""
        return self._traj.segment_at(self._time).label

    def poll_event(self) -> ControllerEvent | None:
        """The oldest unread event, or None."""
        return self._events.popleft() if self._events else None

    def foot_target_base(self) -> np.ndarray | None:
        """(3,) current desired foot position in the base frame, or None when idle."""
        if self._traj is None or self._last_state is None:
            return None
        p, _ = self._traj.sample(self._time)
        return self._last_state.rotation.T @ (p - self._last_state.base_pos)

    def manipulate(self, state: RobotState, leg: str, contact_point_base: np.ndarray,
                   motion_base: np.ndarray) -> bool:
        """Plan lift -> pre-contact -> touch -> push -> retract for leg from the current state; False (and an
        `unreachable` event) if the contact or pre-contact point is out of reach."""
        cfg = self.config
        if leg not in MANIPULATION_LEGS:
            raise ValueError(f"manipulation leg must be one of {MANIPULATION_LEGS}, got {leg!r}")
        contact_b = np.asarray(contact_point_base, dtype=np.float64)
        motion_b = np.asarray(motion_base, dtype=np.float64)
        if contact_b.shape != (3,) or motion_b.shape != (3,) or not (np.all(np.isfinite(contact_b))
                                                                    and np.all(np.isfinite(motion_b))):
            raise ValueError("contact point and motion must be finite (3,) vectors in the base frame")
        if np.linalg.norm(motion_b) < 1e-6:
            raise ValueError("motion vector must be non-zero")
        self._time = state.time
        rot = state.rotation
        to_world = lambda p: state.base_pos + rot @ p  # noqa: E731
        to_base = lambda p: rot.T @ (p - state.base_pos)  # noqa: E731
        direction = motion_b / np.linalg.norm(motion_b)
        pre_b = contact_b - cfg.precontact_offset * direction
        reach = [pre_b, contact_b]
        if cfg.push_reach > 0.0:  # as _reach_points_world
            reach.append(_push_reach_point(contact_b, motion_b, cfg.push_reach))
        for p in reach:
            if not self.model.inverse_kinematics(leg, p, q_init=state.q).success:
                self._events.append(ControllerEvent(time=state.time, kind="unreachable", command="manipulate",
                                                    detail=f"{leg} cannot reach {np.round(p, 3).tolist()}"))
                return False
        li = self.model.leg_index(leg)
        foot_b = self.model.foot_positions_base(state.q)[li]
        lift_b = foot_b + np.array([0.0, 0.0, cfg.lift_height])
        path = [contact_b]
        n_samples = max(2, int(np.ceil(np.linalg.norm(motion_b) / 0.01)))
        for s in np.linspace(0.0, 1.0, n_samples + 1)[1:]:
            res = self.model.inverse_kinematics(leg, contact_b + s * motion_b, q_init=state.q)
            path.append(res.foot_pos)
        segs = [Segment(start=foot_b, end=lift_b, duration=cfg.lift_time, label="lift")]
        # Over a high contact the lifted foot rises further, then descends onto the pre-contact point (as the FSM).
        *vias, _ = clearing_path(lift_b, pre_b, contact_b, cfg.approach_clearance)
        vias = [self.model.inverse_kinematics(leg, p, q_init=state.q).foot_pos for p in vias]
        segs += approach_push_segments(lift_b, vias, pre_b, path, cfg)
        back = path[-1] - cfg.precontact_offset * direction + np.array([0.0, 0.0, 0.03])
        segs.append(Segment(start=path[-1], end=back, duration=cfg.retract_time / 2, label="retract"))
        start = back
        for p in clearing_path(back, lift_b, contact_b, cfg.approach_clearance):
            segs.append(Segment(start=start, end=p, duration=approach_move_time(start, p, cfg), label="return"))
            start = p
        # Paths are planned in the base frame and stored in the world of the (held) trunk at planning time.
        self._traj = FootTrajectory([dataclasses.replace(s, start=to_world(s.start), end=to_world(s.end))
                                     for s in segs], state.time)
        self._to_base = to_base
        self._leg = leg
        self._q_hold = state.q.copy()
        self._held_frame = (rot, state.base_pos.copy(), rot.T @ _GRAVITY_WORLD)
        self._reported = False
        return True

    def step(self, state: RobotState) -> np.ndarray:
        """Torques (12,): impedance + gravity compensation on the manipulating leg, joint PD elsewhere."""
        self._last_state = state
        rot = state.rotation
        self._held_frame = (rot, state.base_pos, rot.T @ _GRAVITY_WORLD)
        return self._torques(state.time, state.q, state.dq, state.base_lin_vel)

    def step_joints(self, time: float, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
        """Torques (12,) as step(), from the time (s), joint angles q (12,) rad and speeds dq (12,) rad/s alone.

        For a trunk the simulator holds still at the pose of the last state given to manipulate() or step():
        that pose is reused and the trunk's velocity is taken as zero, which saves building a RobotState every
        tick. Raises RuntimeError before any state has been seen.
        """
        if self._held_frame is None:
            raise RuntimeError("step_joints needs the trunk pose: call manipulate() or step() with a state first")
        return self._torques(float(time), self.model._check_q(q), self.model._check_q(dq, "dq"), _ZERO3)

    def _torques(self, time: float, q: np.ndarray, dq: np.ndarray, base_lin_vel: np.ndarray) -> np.ndarray:
        self._time = time
        if self._q_hold is None:
            self._q_hold = q.copy()
        rot, base_pos, gravity_base = self._held_frame
        kin = self.model.kinematics(q, dq, gravity_base=gravity_base)
        leg, pos_des, vel_des = -1, _ZERO3, _ZERO3
        if self._leg is not None and self._traj is not None:
            leg = self.model.leg_index(self._leg)
            p_w, v_w = self._traj.sample(time)
            pos_des = rot.T @ (p_w - base_pos)
            vel_des = rot.T @ (v_w - base_lin_vel)
            if self._traj.finished(time) and not self._reported:
                self._events.append(ControllerEvent(time=time, kind="done", command="manipulate"))
                self._reported = True
        return one_leg_torques(kin.jacobians, kin.foot_pos, kin.foot_vel, kin.gravity_torques, q, dq, self._q_hold,
                               self.hold_kp, self.hold_kd, leg, pos_des, vel_des, self.config.gains,
                               self.model.joint_lower, self.model.joint_upper, self.model.torque_limits)
