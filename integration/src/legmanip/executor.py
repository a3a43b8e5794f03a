"""The primitive executor, in the two fidelities of the design notes.

- `full`: the whole Go1 on the ground under legctl's FSM (QP Stand, COM Shift, Manipulation, Post-Act COM
  Shift): MPC on the stance legs, impedance control on the manipulating leg. Evaluation reports this.
- `proxy`: the trunk held at the COM-shifted three-leg pose, the same leg impedance controller and
  manipulation trajectory, stance joints held by PD: no QP, several times cheaper, for training.

An unreachable contact or a fall ends the primitive early and is reported in the result, never hidden.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from dataclasses import dataclass

import numpy as np

import legctl
import legsim
from legctl.state import wrap_angle
from legmanip.geometry import invert, make_transform, matrix_to_quat, quat_to_matrix, yaw_of


@dataclass(frozen=True, kw_only=True)
class ExecutorConfig:
    """Timing, scaling and gains of one primitive (s, m, N/m)."""

    motion_scale_m: float = 0.12  # action motion in [-1, 1]^3 times this is the push vector, m
    settle_s: float = 0.4  # after the primitive, wait at most this long for the object to stop
    settle_speed_mps: float = 0.005
    stand_settle_s: float = 0.5  # full fidelity: QP stand time before the first observation
    stance_kp: float = 60.0  # proxy: joint PD that holds the stance legs, N m/rad
    stance_kd: float = 2.0
    primitive_timeout_s: float = 6.0
    # legctl's ControllerConfig.approach_clearance (m): the foot rises this far above a contact higher than the
    # lift before it descends onto the pre-contact point. 0 is the straight approach, which the bundled push
    # policies were trained with: they push with the foot's way in as much as with the commanded push.
    approach_clearance_m: float = 0.0
    proxy_dt: float = 0.001  # proxy only: simulator and leg-controller period, s (the full robot runs at 1 kHz)
    # legctl's ControllerConfig.reach_crouch (m): how far the COM shift may lower the trunk when a contact is out
    # of the level three-leg stance's reach. 0 keeps the trunk at the stand height, as the bundled push policies
    # were trained and evaluated.
    reach_crouch_m: float = 0.0
    # How far short of the commanded contact point (m), back along the push, the foot centre is sent. The contact
    # is a point on the object's surface and the foot a 2.3 cm sphere: sent to the point itself, the foot centre
    # ends a radius inside the object, so the touch alone shoves it 2-4 cm before the push begins (session 19:
    # level pushes of a standing box commanded as 1 cm moved it 3-5 cm). 0 sends it to the point, as the bundled
    # policies were trained.
    contact_standoff_m: float = 0.0
    # How far past the contact point (m), along the push, the foot must be able to reach for the reach test to pass
    # (legctl's ControllerConfig.push_reach, which is this plus the standoff). The push is clamped to the leg's
    # workspace, so with the object at the edge of it a contact passes the test with a push that never meets the
    # surface: in session 40's probe, 26 of 124 executed steps of multi-push-random (seed 0) moved the object less
    # than 3 mm, most of them 3-5 cm from the goal. 0: the foot centre's target and pre-contact point only, as the
    # bundled policies were trained and evaluated up to legmanip 0.1.39.
    push_reach_m: float = 0.0
    # The manipulating foot's Cartesian stiffness (N/m, the same on x, y, z; legctl's ControllerConfig.gains.kp).
    # The paper's 450, with which every bundled policy was trained. At full fidelity and the flip task's ground
    # friction (1.0), a level push high on a box's back face moves it about 1 cm whatever its length at 450 N/m,
    # and about as commanded at 900 (session 32); the bundled policies act no better stiffer.
    manipulation_kp_n_per_m: float = 450.0

    def __post_init__(self):
        if not (np.isfinite(self.contact_standoff_m) and 0.0 <= self.contact_standoff_m <= 0.05):
            raise ValueError(f"contact_standoff_m must be in [0, 0.05] m, got {self.contact_standoff_m}")
        if not (np.isfinite(self.push_reach_m) and 0.0 <= self.push_reach_m <= 0.1):
            raise ValueError(f"push_reach_m must be in [0, 0.1] m, got {self.push_reach_m}")
        if not (np.isfinite(self.manipulation_kp_n_per_m) and 0.0 < self.manipulation_kp_n_per_m <= 5000.0):
            raise ValueError(f"manipulation_kp_n_per_m must be in (0, 5000] N/m, got {self.manipulation_kp_n_per_m}")


def controller_config_for(config: ExecutorConfig, **settings) -> legctl.ControllerConfig:
    """Returns legctl's default controller settings with this executor's approach, crouch, push reach and push
    stiffness, and `settings` (ControllerConfig fields)."""
    base = legctl.default_config()
    kp = float(config.manipulation_kp_n_per_m)
    # legctl sees the foot centre's target, the standoff short of the surface: the push must reach past both.
    push_reach = config.contact_standoff_m + config.push_reach_m if config.push_reach_m > 0.0 else 0.0
    return dataclasses.replace(base, approach_clearance=config.approach_clearance_m, reach_crouch=config.reach_crouch_m,
                               push_reach=push_reach, gains=dataclasses.replace(base.gains, kp=(kp, kp, kp)),
                               **settings)


def foot_centre_targets(contacts_base: np.ndarray, pushes_base: np.ndarray, standoff_m: float) -> np.ndarray:
    """Returns where the foot centre is sent for contacts (..., 3) and pushes (..., 3) (m, one frame): each contact
    moved `standoff_m` back along its push, so that the foot's surface, not its centre, meets the point."""
    contacts = np.asarray(contacts_base, dtype=np.float64)
    if standoff_m == 0.0:
        return contacts
    pushes = np.asarray(pushes_base, dtype=np.float64)
    length = np.linalg.norm(pushes, axis=-1, keepdims=True)
    if np.any(length < 1e-9):
        raise ValueError("a contact standoff needs non-zero pushes")
    return contacts - standoff_m * pushes / length


@dataclass(frozen=True, kw_only=True)
class PrimitiveResult:
    """What happened when one primitive ran."""

    leg: str
    contact_base: np.ndarray  # (3,) commanded contact point, base frame at observation time, m
    motion_base: np.ndarray  # (3,) commanded push vector, m
    unreachable: bool = False
    fell: bool = False
    timed_out: bool = False
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    contact_error_m: float = float("nan")  # closest approach of the foot centre to its target (the contact point
    # moved back by ExecutorConfig.contact_standoff_m), m
    foot_path_world: np.ndarray | None = None  # (K, 3) foot positions sampled during the primitive
    # First time (s since the primitive began) each controller phase was active: lift, approach, touch, push,
    # hold, retract, return (proxy, sampled every 5 ticks) or the FSM's com_shift ... post_com_shift (full).
    phase_start_s: dict[str, float] = dataclasses.field(default_factory=dict)
    reason: str = ""

    def summary(self) -> dict:
        """Returns the JSON-friendly part of the result."""
        return {
            "leg": self.leg, "unreachable": self.unreachable, "fell": self.fell, "timed_out": self.timed_out,
            "sim_time_s": round(self.sim_time_s, 4), "wall_time_s": round(self.wall_time_s, 4),
            "contact_error_m": None if np.isnan(self.contact_error_m) else round(float(self.contact_error_m), 5),
            "phase_start_s": {phase: round(t, 4) for phase, t in self.phase_start_s.items()},
            "reason": self.reason,
        }


@functools.lru_cache(maxsize=1)
def robot_model() -> legctl.RobotModel:
    """Returns legctl's model of the Go1, loaded from legsim's URDF with legsim's naming."""
    return legctl.RobotModel.from_urdf(str(legsim.urdf_path()), leg_names=legsim.LEG_NAMES,
                                       joint_names=legsim.JOINT_NAMES, foot_frames=legsim.FOOT_NAMES)


_STATE_FIELDS = tuple(f.name for f in dataclasses.fields(legctl.RobotState))


def to_controller_state(sim_state) -> legctl.RobotState:
    """Returns legctl's RobotState from legsim's (the two share field names)."""
    # Called every control tick at full fidelity: the field names are read once, at import.
    return legctl.RobotState(**{name: getattr(sim_state, name) for name in _STATE_FIELDS})


def make_executor(fidelity: str, config: ExecutorConfig):
    """Returns the executor of a fidelity ('proxy' or 'full')."""
    if fidelity == "proxy":
        return ProxyExecutor(config)
    if fidelity == "full":
        return FullExecutor(config)
    raise ValueError(f"unknown fidelity {fidelity!r}; expected 'proxy' or 'full'")


def _settle_object(scene, hold_step, max_s: float, speed: float) -> None:
    """Steps the simulator with `hold_step` until the object is at rest (or `max_s` passes)."""
    sim = scene.sim
    steps = int(round(max_s / sim.dt))
    for i in range(steps):
        hold_step()
        if i % 20 == 19:
            linear, angular = sim.object_velocity(scene.object_name)
            if np.linalg.norm(linear) < speed and np.linalg.norm(angular) < 10 * speed:
                break


class _ReachabilityMixin:
    """The controller's reachability test, shared by both fidelities."""

    def reachable(self, scene, leg: str, contacts_base: np.ndarray, pushes_base: np.ndarray) -> np.ndarray:
        """Returns (K,) bool: which contacts (K, 3) with push vectors (K, 3) (m, base frame now) the leg can
        reach from the current stand, by the test the controller runs before a primitive."""
        targets = foot_centre_targets(contacts_base, pushes_base, self.config.contact_standoff_m)
        return legctl.reachable_contacts(self.model, self.controller_config, to_controller_state(scene.sim.state()),
                                         leg, targets, pushes_base)


class ProxyExecutor(_ReachabilityMixin):
    """Trunk held at the COM-shifted pose; the manipulating leg under legctl's impedance executor."""

    fidelity = "proxy"

    def __init__(self, config: ExecutorConfig):
        self.config = config
        self.model = robot_model()
        self.controller_config = controller_config_for(config, dt=config.proxy_dt)
        self.sim_dt = config.proxy_dt

    def nominal_base_height(self) -> float:
        """Returns the trunk height (m) the controller stands at."""
        return self.controller_config.stand_height

    def prepare(self, scene) -> None:
        """Holds the trunk at the standing pose, feet on the ground, and lets the object settle."""
        sim = scene.sim
        state = sim.state()
        stand_pose = make_transform(quat_to_matrix(state.base_quat), state.base_pos)
        stand_q = self._standing_q(state.base_pos[2])
        sim.set_robot_state(state.base_pos, state.base_quat, stand_q)
        sim.hold_base(stand_pose)
        scene.executor_state["stand_pose"] = stand_pose
        scene.executor_state["stand_q"] = stand_q
        _settle_object(scene, self._holding_step(sim), 1.0, self.config.settle_speed_mps)

    def _standing_q(self, base_height: float) -> np.ndarray:
        """Returns joint angles that put each foot under its hip on the ground at this trunk height."""
        q = np.tile(legsim.robot.STANDING_LEG_Q, 4).astype(float)
        feet = self.model.foot_positions_base(q)
        for leg in self.model.leg_names:
            li = self.model.leg_index(leg)
            target = feet[li].copy()
            target[2] = -base_height + self.controller_config.foot_radius
            q[self.model.leg_joints(leg)] = self.model.inverse_kinematics(leg, target, q_init=q).q_leg
        return q

    def execute(self, scene, leg: str, contact_base: np.ndarray, motion: np.ndarray, frames=None) -> PrimitiveResult:
        """Runs one primitive: COM-shift pose, lift, pre-contact, touch, push, retract, back to stand."""
        started = time.perf_counter()
        sim, config = scene.sim, self.config
        t0 = sim.time
        push = np.asarray(motion, dtype=np.float64) * config.motion_scale_m
        target = foot_centre_targets(contact_base, push, config.contact_standoff_m)
        stand_pose, stand_q = scene.executor_state["stand_pose"], scene.executor_state["stand_q"]

        def result(**fields) -> PrimitiveResult:
            return PrimitiveResult(leg=leg, contact_base=contact_base, motion_base=push, sim_time_s=sim.time - t0,
                                   wall_time_s=time.perf_counter() - started, **fields)

        # COM shift: the (held) trunk moves to the three-leg pose, crouched as the FSM would for this contact
        stand_state = dataclasses.replace(to_controller_state(sim.state()), base_pos=stand_pose[:3, 3].copy(),
                                          base_quat=matrix_to_quat(stand_pose[:3, :3]), q=stand_q.copy())
        try:
            shifted, _ = legctl.manipulation_pose(self.model, self.controller_config, stand_state, leg, target, push)
        except legctl.UnreachableError as error:
            return result(unreachable=True, reason=str(error))
        shifted_pose = make_transform(quat_to_matrix(shifted.base_quat), shifted.base_pos)
        sim.set_robot_state(shifted.base_pos, shifted.base_quat, shifted.q)
        sim.hold_base(shifted_pose)
        stand_to_shifted = invert(shifted_pose) @ stand_pose
        contact_shifted = stand_to_shifted[:3, :3] @ target + stand_to_shifted[:3, 3]
        push_shifted = stand_to_shifted[:3, :3] @ push

        # Manipulation: legctl's leg impedance executor tracks lift, pre-contact, touch, push, retract
        leg_controller = legctl.LegImpedanceExecutor(self.model, self.controller_config,
                                                     hold_kp=config.stance_kp, hold_kd=config.stance_kd)
        if not leg_controller.manipulate(to_controller_state(sim.state()), leg, contact_shifted, push_shifted):
            event = leg_controller.poll_event()
            self._return_to_stand(scene)
            return result(unreachable=True, reason=event.detail if event else "unreachable")
        li = self.model.leg_index(leg)
        path, contact_error, phase_start = [], float("nan"), {}
        # The trunk is held still at the shifted pose: each tick needs only the joints (no RobotState built).
        for k in range(int(round(config.primitive_timeout_s / sim.dt))):
            q, dq = sim.joint_state()
            sim.step(leg_controller.step_joints(sim.time, q, dq))
            # Read every 5 ticks: every tick would add 1-3 % to the proxy tick (legctl bench, proxy_phase_us).
            if k % 5 == 0 and (phase := leg_controller.phase):
                phase_start.setdefault(phase, sim.time - t0)
            if k % 10 == 0:
                path.append(self.model.foot_positions_world(shifted.base_pos, shifted.base_quat, q)[li])
            if k % 5 == 0:  # closest approach of the foot to the commanded contact point
                gap = float(np.linalg.norm(self.model.foot_positions_base(q)[li] - contact_shifted))
                contact_error = gap if np.isnan(contact_error) else min(contact_error, gap)
            if frames is not None and k % 40 == 0:
                frames.append(sim.render(320, 240))
            if leg_controller.done:
                break
        else:
            self._return_to_stand(scene)
            return result(timed_out=True, contact_error_m=contact_error, foot_path_world=np.array(path),
                          phase_start_s=phase_start)

        # Post-act: back to the four-leg stand; the object settles
        self._return_to_stand(scene)
        return result(contact_error_m=contact_error, foot_path_world=np.array(path), phase_start_s=phase_start)

    def _return_to_stand(self, scene) -> None:
        sim = scene.sim
        stand_pose, stand_q = scene.executor_state["stand_pose"], scene.executor_state["stand_q"]
        sim.set_robot_state(stand_pose[:3, 3], matrix_to_quat(stand_pose[:3, :3]), stand_q)
        sim.hold_base(stand_pose)
        _settle_object(scene, self._holding_step(sim), self.config.settle_s, self.config.settle_speed_mps)

    def _holding_step(self, sim):
        """Returns a function that steps the simulator once with every joint held by the stance PD."""
        hold = legctl.LegImpedanceExecutor(self.model, self.controller_config, hold_kp=self.config.stance_kp,
                                           hold_kd=self.config.stance_kd)
        hold.step(to_controller_state(sim.state()))  # the trunk pose and the angles to hold

        def step() -> None:
            sim.step(hold.step_joints(sim.time, *sim.joint_state()))
        return step


class FullExecutor(_ReachabilityMixin):
    """The whole robot on the ground under legctl's loco-manipulation FSM."""

    fidelity = "full"

    def __init__(self, config: ExecutorConfig):
        self.config = config
        self.model = robot_model()
        self.controller_config = controller_config_for(config)
        self.sim_dt = self.controller_config.dt

    def nominal_base_height(self) -> float:
        """Returns the trunk height (m) the controller stands at."""
        return self.controller_config.stand_height

    def prepare(self, scene) -> None:
        """Stands the robot up under the QP stand and lets the object settle."""
        controller = legctl.LocoManipController(self.model, self.controller_config)
        scene.executor_state["controller"] = controller
        controller.stand()
        self._run(scene, controller, self.config.stand_settle_s)
        _settle_object(scene, lambda: self._control_step(scene, controller), 1.0, self.config.settle_speed_mps)

    def _control_step(self, scene, controller) -> None:
        scene.sim.step(controller.step(to_controller_state(scene.sim.state())))

    def _run(self, scene, controller, seconds: float) -> None:
        for _ in range(int(round(seconds / scene.sim.dt))):
            self._control_step(scene, controller)

    def execute(self, scene, leg: str, contact_base: np.ndarray, motion: np.ndarray, frames=None) -> PrimitiveResult:
        """Runs one primitive through the FSM until it reports done, unreachable, timeout or a fall."""
        started = time.perf_counter()
        sim, config = scene.sim, self.config
        controller = scene.executor_state["controller"]
        # The scene's controller was made by the executor that prepared it; this primitive runs with this
        # executor's approach, crouch, push reach and foot stiffness (an env's start phase flips with the task's
        # settings, its caller pushes with others).
        own = {name: getattr(self.controller_config, name)
               for name in ("approach_clearance", "reach_crouch", "push_reach", "gains")}
        if any(getattr(controller.config, name) != value for name, value in own.items()):
            controller.config = dataclasses.replace(controller.config, **own)
        t0 = sim.time
        push = np.asarray(motion, dtype=np.float64) * config.motion_scale_m
        while controller.poll_event() is not None:  # events of earlier commands (the stand) are history
            pass
        target = foot_centre_targets(contact_base, push, config.contact_standoff_m)
        base_pose = scene.base_pose()
        contact_world = base_pose[:3, :3] @ target + base_pose[:3, 3]
        controller.manipulate(leg, target, push)
        li = self.model.leg_index(leg)
        path, contact_error, phase_start = [], float("nan"), {}
        fell = unreachable = timed_out = finished = False
        detail = ""
        n_max = int(round(config.primitive_timeout_s / sim.dt))
        for k in range(n_max):
            self._control_step(scene, controller)
            phase_start.setdefault(controller.phase or controller.fsm_state, sim.time - t0)
            if k % 10 == 0:
                state = sim.state()
                foot = self.model.foot_positions_world(state.base_pos, state.base_quat, state.q)[li]
                path.append(foot)
                gap = float(np.linalg.norm(foot - contact_world))
                contact_error = gap if np.isnan(contact_error) else min(contact_error, gap)
            if frames is not None and k % 40 == 0:
                frames.append(sim.render(320, 240))
            event = controller.poll_event()
            if event is None:
                continue
            detail = event.detail or detail
            fell |= event.kind == "fell"
            if event.command == "manipulate":
                unreachable |= event.kind == "unreachable"
                timed_out |= event.kind == "timeout"  # the controller then retracts the leg and reports done
                finished |= event.kind == "done"
            if fell or unreachable or finished:
                break
        else:
            timed_out = True
        outcome = "fell" if fell else "unreachable" if unreachable else "timeout" if timed_out else "done"
        if outcome != "fell":
            _settle_object(scene, lambda: self._control_step(scene, controller), config.settle_s,
                           config.settle_speed_mps)
        return PrimitiveResult(
            leg=leg, contact_base=contact_base, motion_base=push, unreachable=outcome == "unreachable",
            fell=outcome == "fell", timed_out=outcome == "timeout", sim_time_s=sim.time - t0,
            wall_time_s=time.perf_counter() - started, contact_error_m=contact_error,
            foot_path_world=np.array(path), phase_start_s=phase_start, reason=detail)


def walk_to(scene, target: tuple[float, float, float], settle_s: float = 0.3, frames: list | None = None) -> dict:
    """Walks the robot of a full-fidelity scene (legctl's Walking state) to `target` (x, y, yaw; world frame, m,
    rad) and returns what happened: the event ("done", "timeout" or "fell"), `fell`, the FSM state, the sim time
    taken (s), the position and yaw errors at the end (m, rad) and the object's xy in the base frame then (m).

    legctl ends the walk itself: at the target's tolerance, or stalled within a few centimetres of it, or at its
    timeout, after which the trot is stopped with stand(). The function returns only with the FSM back in QP Stand
    (or fallen), after `settle_s` (s) more of QP stand unless it fell. ValueError for a scene no full executor
    prepared (the proxy holds the trunk; nothing walks). `frames`: a list to append RGB frames of the walk to
    (320 x 240, every 40 sim steps, as the primitives record theirs).
    """
    controller = scene.executor_state.get("controller")
    if controller is None:
        raise ValueError("walk_to needs a scene prepared by the full-fidelity executor (the proxy cannot walk)")
    if len(target) != 3 or not all(np.isfinite(v) for v in target):
        raise ValueError(f"walk target must be three finite numbers (x, y, yaw), got {target}")
    if not (np.isfinite(settle_s) and settle_s >= 0):
        raise ValueError(f"settle_s must be >= 0 s, got {settle_s}")
    sim = scene.sim
    t0 = sim.time
    while controller.poll_event() is not None:  # events of earlier commands are history
        pass
    controller.walk_to(*target)
    limit = int(round((controller.config.walk_timeout + 5.0) / sim.dt))
    kind, stop_requested = "timeout", False
    for k in range(limit):
        sim.step(controller.step(to_controller_state(sim.state())))
        if frames is not None and k % 40 == 0:
            frames.append(sim.render(320, 240))
        event = controller.poll_event()
        if event is not None and event.kind == "fell":
            kind = "fell"
            break
        if event is not None and event.command == "walk_to" and event.kind in ("done", "timeout"):
            kind = event.kind
            if controller.fsm_state == "qp_stand":
                break
            stop_requested = True  # a walk timeout leaves the trot running: stop it
            controller.stand()
        if stop_requested and controller.fsm_state == "qp_stand":
            break
    if kind != "fell":
        for _ in range(int(round(settle_s / sim.dt))):
            sim.step(controller.step(to_controller_state(sim.state())))
    base = scene.base_pose()
    error = float(np.linalg.norm(base[:2, 3] - np.array(target[:2])))
    object_base = (invert(base) @ scene.object_pose())[:2, 3]
    return {"event": kind, "fell": kind == "fell", "fsm_state": controller.fsm_state,
            "sim_time_s": round(sim.time - t0, 3),
            "target": [round(float(v), 4) for v in target], "position_error_m": round(error, 4),
            "yaw_error_rad": round(abs(wrap_angle(target[2] - yaw_of(base[:3, :3]))), 4),
            "object_base_xy": np.round(object_base, 4).tolist()}
