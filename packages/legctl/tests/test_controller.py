"""FSM transitions, events and MPC failure handling on scripted (kinematic) state streams."""

import copy
import dataclasses

import numpy as np
import pytest

from legctl import (
    ControllerConfig,
    ImpedanceGains,
    LocoManipController,
    MPCError,
    RobotState,
    UnreachableError,
    crouch_levels,
    default_config,
    manipulation_pose,
    reachable_contacts,
    reachable_points_by_crouch,
)
from legctl.state import matrix_to_quat, rpy_to_matrix, yaw_matrix

FAST = dict(com_shift_time=0.3, lift_time=0.15, touch_time=0.1, push_speed=0.4, push_hold_time=0.05,
            retract_time=0.15, settle_time=0.1, approach_speed=0.8, place_time=0.2)


class KinematicPlant:
    """A scripted robot that tracks the controller's references perfectly (no dynamics): the CoM follows the
    MPC's CoM reference, an impedance-controlled foot follows its target (by IK), walking integrates the
    velocity command. Enough to drive the FSM through its states."""

    def __init__(self, model, height=0.28):
        self.model = model
        self.q = np.tile([0.0, 0.9, -1.8], 4)
        feet = model.foot_positions_base(self.q)
        self.base_pos = np.array([0.0, 0.0, height])
        del feet
        self.yaw = 0.0
        self.time = 0.0
        self.rpy_override = None
        self.track_feet = True  # IK the impedance-controlled feet onto their targets
        self.track_height = False  # the trunk follows the CoM reference's height too (a crouch)

    def state(self) -> RobotState:
        rpy = self.rpy_override if self.rpy_override is not None else np.array([0.0, 0.0, self.yaw])
        return RobotState(time=self.time, base_pos=self.base_pos.copy(),
                          base_quat=matrix_to_quat(rpy_to_matrix(rpy)), base_lin_vel=np.zeros(3),
                          base_ang_vel=np.zeros(3), q=self.q.copy(), dq=np.zeros(12),
                          foot_contact=np.ones(4, bool))

    def step(self, controller) -> np.ndarray:
        tau = controller.step(self.state())
        dt = controller.config.dt
        com_ref = controller.com_reference
        rot = yaw_matrix(self.yaw)
        if controller.fsm_state == "walking":
            vx, vy, wz = controller.velocity_command
            self.base_pos[:2] += np.array([vx, vy]) * dt
            self.yaw += wz * dt
        elif com_ref is not None:
            com_w = self.base_pos + rot @ self.model.com_base(self.q)
            self.base_pos[:2] += (com_ref - com_w)[:2]
            if self.track_height:
                self.base_pos[2] += (com_ref - com_w)[2]
        targets = controller.foot_targets_world if self.track_feet else np.full((4, 3), np.nan)
        for leg, name in enumerate(self.model.leg_names):
            if np.all(np.isfinite(targets[leg])):
                target_b = rot.T @ (targets[leg] - self.base_pos)
                res = self.model.inverse_kinematics(name, target_b, q_init=self.q, max_iter=5)
                self.q[self.model.leg_joints(name)] = res.q_leg
        self.time += dt
        return tau


def _run(plant, controller, seconds, until=None):
    visited = []
    for _ in range(int(round(seconds / controller.config.dt))):
        tau = plant.step(controller)
        assert tau.shape == (12,) and np.all(np.isfinite(tau))
        assert np.all(np.abs(tau) <= controller.model.torque_limits + 1e-9)
        key = (controller.fsm_state, controller.phase)
        if not visited or visited[-1] != key:
            visited.append(key)
        if until is not None and until(controller):
            break
    return visited


@pytest.fixture()
def fast_controller(model):
    return LocoManipController(model, dataclasses.replace(default_config(), **FAST))


def test_manipulation_runs_the_paper_fsm(model, fast_controller):
    ctl = fast_controller
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.1)
    assert ctl.fsm_state == "qp_stand"
    hip = model.hip_positions[0]
    contact = np.array([hip[0] + 0.1, 0.13, -0.2])
    assert ctl.manipulate("FL", contact, np.array([0.06, 0.0, 0.0]))
    ctl.walk_to(0.3, 0.0, 0.0)  # queued: the paper's Post-Act COM Shift -> Walking
    visited = _run(plant, ctl, 8.0, until=lambda c: c.fsm_state == "walking")
    states = [v[0] for v in visited]
    # QP Stand -> COM Shift -> Manipulation -> Post-Act COM Shift -> (QP Stand) -> Walking, in that order
    order = [s for i, s in enumerate(states) if i == 0 or states[i - 1] != s]
    assert order == ["com_shift", "manipulation", "post_com_shift", "qp_stand", "walking"]
    phases = [p for s, p in visited if s == "manipulation"]
    for expected in ("lift", "approach", "touch", "push", "hold", "retract"):
        assert expected in phases, (expected, phases)
    assert phases.index("approach") < phases.index("touch") < phases.index("push") < phases.index("retract")
    kinds = [(e.kind, e.command) for e in ctl.events]
    assert ("done", "manipulate") in kinds
    event = ctl.poll_event()
    assert event.kind == "done" and ctl.poll_event() is None


def test_a_copy_mid_manipulation_commands_what_its_original_does_and_keeps_its_own_state(model, fast_controller):
    ctl, plant = fast_controller, KinematicPlant(model)
    _run(plant, ctl, 0.1)
    hip = model.hip_positions[0]
    assert ctl.manipulate("FL", np.array([hip[0] + 0.1, 0.13, -0.2]), np.array([0.06, 0.0, 0.0]))
    _run(plant, ctl, 0.6)  # past the COM shift: the MPC has solved and holds its solvers
    assert ctl.fsm_state == "manipulation" and ctl.mpc._solvers
    twin, twin_plant = copy.deepcopy(ctl), copy.deepcopy(plant)
    assert twin.model is ctl.model  # the robot model is shared, as documented
    assert not any(solver in ctl.mpc._solvers.values() for solver in twin.mpc._solvers.values())
    for _ in range(400):
        np.testing.assert_array_equal(plant.step(ctl), twin_plant.step(twin))
        assert (ctl.fsm_state, ctl.phase) == (twin.fsm_state, twin.phase)
    # Running the copy on alone leaves the original where it was.
    state, phase, events = ctl.fsm_state, ctl.phase, len(ctl.events)
    _run(twin_plant, twin, 3.0, until=lambda c: c.fsm_state == "qp_stand")
    assert (ctl.fsm_state, ctl.phase, len(ctl.events)) == (state, phase, events)
    assert twin.fsm_state == "qp_stand" and len(twin.events) > events


def test_precontact_point_is_offset_along_the_motion(model, fast_controller):
    ctl = fast_controller
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.05)
    state = plant.state()
    contact_b = np.array([0.3, 0.13, -0.2])
    motion_b = np.array([0.0, 0.08, 0.0])
    assert ctl.manipulate("FL", contact_b, motion_b)
    _run(plant, ctl, 5.0, until=lambda c: c.phase == "touch")
    seg = ctl._foot_traj.segment_at(plant.time)
    contact_w = state.base_pos + state.rotation @ contact_b
    np.testing.assert_allclose(seg.end, contact_w, atol=1e-9)
    np.testing.assert_allclose(seg.start, contact_w - 0.04 * np.array([0, 1.0, 0]), atol=1e-9)


def test_unreachable_contact_is_reported_not_executed(model, fast_controller):
    ctl = fast_controller
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.05)
    assert not ctl.manipulate("FL", np.array([0.8, 0.1, -0.1]), np.array([0.1, 0, 0]))
    assert ctl.fsm_state == "qp_stand"
    event = ctl.poll_event()
    assert event.kind == "unreachable" and "cannot reach" in event.detail


def test_reachable_contacts_agrees_with_what_the_fsm_accepts(model, fast_controller):
    plant = KinematicPlant(model)
    _run(plant, fast_controller, 0.05)
    state = plant.state()
    hip = model.hip_positions[0]
    # in reach; far ahead; reachable contact whose pre-contact point (4 cm back along the push) is not;
    # one the right-front foot would need to cross the body for
    contacts = np.array([[hip[0] + 0.1, 0.13, -0.2], [0.8, 0.1, -0.1], [hip[0] + 0.1, 0.13, -0.2],
                         [hip[0] + 0.1, 0.13, -0.2]])
    motions = np.array([[0.06, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, -0.05], [0.06, 0.0, 0.0]])
    legs = ["FL", "FL", "FL", "FR"]
    answers = [bool(reachable_contacts(model, fast_controller.config, state, leg, c[None], m[None])[0])
               for leg, c, m in zip(legs, contacts, motions, strict=True)]
    assert answers[0] and not answers[1]
    for leg, c, m, expected in zip(legs, contacts, motions, answers, strict=True):
        ctl = LocoManipController(model, fast_controller.config)
        fresh = KinematicPlant(model)
        _run(fresh, ctl, 0.05)
        assert ctl.manipulate(leg, c, m) == expected, (leg, c, m)
    # batched call gives the per-row answers; the test has no side effects on a controller
    batch = reachable_contacts(model, fast_controller.config, state, "FL", contacts[:3], motions[:3])
    assert batch.tolist() == answers[:3]


# A contact 3 cm above the ground, 45 cm ahead of the trunk: beyond the front-left foot's reach from the level
# COM-shifted stance (about 43 cm there), within it from a 5 cm crouch (about 47 cm).
FAR_LOW_CONTACT = np.array([0.45, 0.13, -0.25])
FORWARD_PUSH = np.array([0.03, 0.0, 0.0])


def test_a_crouch_reaches_a_far_low_contact_that_the_level_stance_cannot(model, fast_controller):
    plant = KinematicPlant(model)
    _run(plant, fast_controller, 0.05)
    state = plant.state()
    level = fast_controller.config
    crouching = dataclasses.replace(level, reach_crouch=0.05)
    assert crouch_levels(level) == (0.0,) and crouch_levels(crouching) == (0.0, 0.025, 0.05)
    assert not reachable_contacts(model, level, state, "FL", FAR_LOW_CONTACT[None], FORWARD_PUSH[None])[0]
    assert reachable_contacts(model, crouching, state, "FL", FAR_LOW_CONTACT[None], FORWARD_PUSH[None])[0]
    with pytest.raises(UnreachableError, match="cannot reach"):
        manipulation_pose(model, level, state, "FL", FAR_LOW_CONTACT, FORWARD_PUSH)
    pose, drop = manipulation_pose(model, crouching, state, "FL", FAR_LOW_CONTACT, FORWARD_PUSH)
    assert drop in (0.025, 0.05)
    assert pose.base_pos[2] == pytest.approx(state.base_pos[2] - drop, abs=2e-3)
    # a contact the level stance reaches is pushed from the level stance, crouch allowed or not
    near = np.array([model.hip_positions[0][0] + 0.1, 0.13, -0.2])
    assert manipulation_pose(model, crouching, state, "FL", near, FORWARD_PUSH)[1] == 0.0
    # what is out of reach even crouched says so, and how far short it is from the deepest crouch
    with pytest.raises(UnreachableError, match=r"trunk lowered 5.0 cm\): .* cm short"):
        manipulation_pose(model, crouching, state, "FL", np.array([0.7, 0.13, -0.25]), FORWARD_PUSH)


def test_reach_per_crouch_level_rebuilds_reachable_contacts(model, fast_controller):
    # a contact with its motion is reachable iff some crouch level reaches both its pre-contact point and itself
    plant = KinematicPlant(model)
    _run(plant, fast_controller, 0.05)
    state = plant.state()
    crouching = dataclasses.replace(fast_controller.config, reach_crouch=0.05)
    rng = np.random.default_rng(3)
    contacts = np.column_stack([rng.uniform(0.15, 0.55, 120), rng.uniform(-0.2, 0.25, 120),
                                rng.uniform(-0.32, -0.05, 120)])
    motions = rng.normal(size=(120, 3)) * 0.04
    expected = reachable_contacts(model, crouching, state, "FL", contacts, motions)
    assert 10 < expected.sum() < 110  # both answers are well represented
    pre = contacts - crouching.precontact_offset * motions / np.linalg.norm(motions, axis=1, keepdims=True)
    at_pre = reachable_points_by_crouch(model, crouching, state, "FL", pre)
    at_contact = reachable_points_by_crouch(model, crouching, state, "FL", contacts)
    assert at_pre.shape == at_contact.shape == (3, 120)
    assert np.array_equal((at_pre & at_contact).any(axis=0), expected)
    # the far low contact: out of the level stance's reach, in a crouch's
    rows = reachable_points_by_crouch(model, crouching, state, "FL", FAR_LOW_CONTACT[None])[:, 0]
    assert not rows[0] and rows[1:].any()
    with pytest.raises(ValueError, match=r"\(K, 3\)"):
        reachable_points_by_crouch(model, crouching, state, "FL", np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        reachable_points_by_crouch(model, crouching, state, "FL", np.full((1, 3), np.inf))
    with pytest.raises(ValueError, match="manipulation leg"):
        reachable_points_by_crouch(model, crouching, state, "RR", np.zeros((1, 3)))


def test_the_fsm_crouches_to_push_a_far_low_contact_and_stands_back_up(model):
    config = dataclasses.replace(default_config(), **FAST, reach_crouch=0.05)
    ctl = LocoManipController(model, config)
    plant = KinematicPlant(model)
    plant.track_height = True
    _run(plant, ctl, 0.05)
    start = plant.state()
    contact_w = start.base_pos + start.rotation @ FAR_LOW_CONTACT
    assert ctl.manipulate("FL", FAR_LOW_CONTACT, FORWARD_PUSH)
    assert ctl.crouch in (0.025, 0.05)
    heights, gaps = [], []
    li = model.leg_index("FL")

    def watch(c):
        if c.fsm_state == "manipulation":
            heights.append(plant.base_pos[2])
            foot = plant.base_pos + yaw_matrix(plant.yaw) @ model.foot_positions_base(plant.q)[li]
            gaps.append(float(np.linalg.norm(foot - contact_w)))
        return any(e.kind == "done" and e.command == "manipulate" for e in c.events)

    _run(plant, ctl, 10.0, until=watch)
    assert any(e.kind == "done" and e.command == "manipulate" for e in ctl.events)
    assert min(heights) == pytest.approx(start.base_pos[2] - ctl.crouch, abs=5e-3)
    assert min(gaps) < 0.01, f"the foot came only {min(gaps):.3f} m from the contact"
    _run(plant, ctl, 1.0)  # QP Stand raises the trunk back to the stand height
    assert plant.base_pos[2] == pytest.approx(start.base_pos[2], abs=5e-3)


# 42 cm ahead, 3 cm above the ground: the front-left foot reaches it from the level COM-shifted stance, but not
# 2 cm further along a forward push (the edge lies near 43 cm).
EDGE_CONTACT = np.array([0.42, 0.13, -0.25])


def test_push_reach_refuses_a_contact_whose_push_the_workspace_would_clamp(model, fast_controller):
    plant = KinematicPlant(model)
    _run(plant, fast_controller, 0.05)
    state = plant.state()
    plain = fast_controller.config
    asking = dataclasses.replace(plain, push_reach=0.02)
    forward, short, inner = EDGE_CONTACT, np.array([0.005, 0.0, 0.0]), np.array([0.30, 0.13, -0.2])
    assert reachable_contacts(model, plain, state, "FL", forward[None], FORWARD_PUSH[None])[0]
    assert not reachable_contacts(model, asking, state, "FL", forward[None], FORWARD_PUSH[None])[0]
    # a push shorter than push_reach is asked to reach only its own end; one well inside the workspace passes
    assert reachable_contacts(model, asking, state, "FL", forward[None], short[None])[0]
    assert reachable_contacts(model, asking, state, "FL", inner[None], FORWARD_PUSH[None])[0]
    with pytest.raises(UnreachableError, match="cannot reach"):
        manipulation_pose(model, asking, state, "FL", forward, FORWARD_PUSH)
    # the FSM runs the same test: it refuses the primitive and says so
    ctl = LocoManipController(model, asking)
    _run(KinematicPlant(model), ctl, 0.05)
    assert not ctl.manipulate("FL", forward, FORWARD_PUSH)
    _run(KinematicPlant(model), ctl, 0.01)
    assert ctl.poll_event().kind == "unreachable"


def test_the_proxy_executor_asks_for_the_push_reach_too(model):
    from legctl import LegImpedanceExecutor

    state = KinematicPlant(model).state()
    contact = np.array([0.47, 0.13, -0.25])  # the held trunk's edge lies near 48 cm
    plain = dataclasses.replace(default_config(), **FAST)
    assert LegImpedanceExecutor(model, plain).manipulate(state, "FL", contact, FORWARD_PUSH)
    executor = LegImpedanceExecutor(model, dataclasses.replace(plain, push_reach=0.02))
    assert not executor.manipulate(state, "FL", contact, FORWARD_PUSH)
    assert executor.poll_event().kind == "unreachable"


@pytest.mark.parametrize("reach", [-0.01, float("nan"), 0.5])
def test_a_bad_push_reach_is_named(reach):
    with pytest.raises(ValueError, match="push_reach"):
        ControllerConfig(push_reach=reach)


@pytest.mark.parametrize("crouch", [-0.01, float("nan"), 0.2])
def test_a_bad_reach_crouch_is_named(crouch):
    with pytest.raises(ValueError, match="reach_crouch"):
        ControllerConfig(reach_crouch=crouch)


def test_reachable_contacts_rejects_bad_input(model):
    state = KinematicPlant(model).state()
    config = default_config()
    with pytest.raises(ValueError, match=r"\(K, 3\)"):
        reachable_contacts(model, config, state, "FL", np.zeros(3), np.ones(3))
    with pytest.raises(ValueError, match="finite"):
        reachable_contacts(model, config, state, "FL", np.full((1, 3), np.nan), np.ones((1, 3)))
    with pytest.raises(ValueError, match="non-zero"):
        reachable_contacts(model, config, state, "FL", np.zeros((1, 3)), np.zeros((1, 3)))
    with pytest.raises(ValueError, match="manipulation leg"):
        reachable_contacts(model, config, state, "RL", np.zeros((1, 3)), np.ones((1, 3)))


def test_bad_commands_raise(model, fast_controller):
    ctl = fast_controller
    with pytest.raises(RuntimeError, match="step"):
        ctl.manipulate("FL", np.array([0.3, 0.1, -0.2]), np.array([0.1, 0, 0]))
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.01)
    with pytest.raises(ValueError, match="manipulation leg"):
        ctl.manipulate("RL", np.array([0.3, 0.1, -0.2]), np.array([0.1, 0, 0]))
    with pytest.raises(ValueError, match="finite"):
        ctl.manipulate("FL", np.array([np.nan, 0.1, -0.2]), np.array([0.1, 0, 0]))
    with pytest.raises(ValueError, match="non-zero"):
        ctl.manipulate("FL", np.array([0.3, 0.1, -0.2]), np.zeros(3))
    with pytest.raises(ValueError, match="finite"):
        ctl.walk_to(np.inf, 0.0, 0.0)
    with pytest.raises(TypeError, match="RobotState"):
        ctl.step("not a state")


def test_manipulation_timeout_retracts(model):
    cfg = dataclasses.replace(default_config(), **{**FAST, "manipulation_timeout": 0.3, "push_speed": 0.05})
    ctl = LocoManipController(model, cfg)
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.05)
    assert ctl.manipulate("FR", np.array([0.3, -0.13, -0.2]), np.array([0.1, 0, 0]))
    _run(plant, ctl, 10.0, until=lambda c: not c.busy)
    kinds = [e.kind for e in ctl.events]
    assert "timeout" in kinds and kinds[-1] == "done"
    assert ctl.fsm_state == "qp_stand"


def test_lift_leg_holds_and_moves_then_stands(model, fast_controller):
    ctl = fast_controller
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.05)
    target = model.foot_positions_base(plant.q)[1] + np.array([0.06, 0.0, 0.08])
    assert ctl.lift_leg("FR", target)
    _run(plant, ctl, 3.0, until=lambda c: c.phase == "hold")
    assert ctl.fsm_state == "manipulation" and ctl.manipulating_leg == "FR"
    _run(plant, ctl, 0.1)
    assert ctl.phase == "hold"  # holds until told otherwise
    assert ctl.lift_leg("FR", target + np.array([0.03, 0.0, 0.02]))
    _run(plant, ctl, 2.0, until=lambda c: c.phase == "hold")
    ctl.stand()
    _run(plant, ctl, 5.0, until=lambda c: not c.busy)
    assert ctl.fsm_state == "qp_stand"
    assert ("done", "lift_leg") in [(e.kind, e.command) for e in ctl.events]


def test_walk_to_commands_velocity_and_stops(model, fast_controller):
    ctl = fast_controller
    plant = KinematicPlant(model)
    plant.track_feet = False  # the FSM only needs the base to follow the velocity command
    _run(plant, ctl, 0.05)
    ctl.walk_to(0.2, -0.08, 0.3)
    _run(plant, ctl, 0.3)
    assert ctl.fsm_state == "walking"
    vx, vy, wz = ctl.velocity_command
    assert vx > 0 and vy < 0 and wz > 0
    assert np.hypot(vx, vy) <= ctl.config.walk_speed + 1e-9
    _run(plant, ctl, 20.0, until=lambda c: not c.busy)
    assert ctl.fsm_state == "qp_stand"
    assert ("done", "walk_to") in [(e.kind, e.command) for e in ctl.events]
    assert np.hypot(plant.base_pos[0] - 0.2, plant.base_pos[1] + 0.08) < 0.03
    assert abs(plant.yaw - 0.3) < 0.04


class StuckPlant(KinematicPlant):
    """Walks as commanded until 3 cm from x = 0.2, then no longer moves: a trot that cannot track small speeds."""

    def step(self, controller) -> np.ndarray:
        before = self.base_pos.copy()
        tau = super().step(controller)
        if self.base_pos[0] > 0.17:
            self.base_pos[:2] = before[:2]
        return tau


def test_walk_that_stalls_near_the_target_stops_and_says_how_far(model, fast_controller):
    ctl = fast_controller
    plant = StuckPlant(model)
    plant.track_feet = False
    _run(plant, ctl, 0.05)
    ctl.walk_to(0.2, 0.0, 0.0)
    _run(plant, ctl, 10.0, until=lambda c: not c.busy)
    assert ctl.fsm_state == "qp_stand"  # long before the 40 s timeout
    done = [e for e in ctl.events if e.command == "walk_to"]
    assert [e.kind for e in done] == ["done"]
    assert "0.03" in done[0].detail and "no closer" in done[0].detail
    assert done[0].time < 6.0


def test_reissued_walk_restarts_the_timeout(model):
    ctl = LocoManipController(model, dataclasses.replace(default_config(), walk_timeout=1.0, **FAST))
    plant = KinematicPlant(model)
    plant.track_feet = False
    _run(plant, ctl, 0.05)
    ctl.walk_to(3.0, 0.0, 0.0)  # too far for 1 s
    for _ in range(3):
        _run(plant, ctl, 0.8)
        ctl.walk_to(3.0, 0.0, 0.0)  # re-commanded before each timeout
    assert ctl.fsm_state == "walking"
    assert "timeout" not in [e.kind for e in ctl.events]
    _run(plant, ctl, 1.5)
    assert "timeout" in [e.kind for e in ctl.events]


def test_fall_goes_limp(model, fast_controller):
    ctl = fast_controller
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.05)
    plant.rpy_override = np.array([np.radians(50.0), 0.0, 0.0])
    state = dataclasses.replace(plant.state(), dq=np.full(12, 2.0))
    tau = ctl.step(state)
    assert ctl.fsm_state == "fallen"
    np.testing.assert_allclose(tau, -ctl.config.limp_damping * 2.0)
    assert ctl.poll_event().kind == "fell"
    low = dataclasses.replace(plant.state(), base_pos=np.array([0.0, 0.0, 0.1]))
    ctl2 = LocoManipController(model, dataclasses.replace(default_config(), **FAST))
    ctl2.step(low)
    assert ctl2.fsm_state == "fallen"
    with pytest.raises(RuntimeError, match="fallen"):
        ctl2.walk_to(1.0, 0.0, 0.0)


def test_mpc_failure_falls_back_then_raises_when_asked(model, monkeypatch):
    ctl = LocoManipController(model, dataclasses.replace(default_config(), **FAST))
    plant = KinematicPlant(model)
    _run(plant, ctl, 0.2)  # some good solves first

    def broken(*args, **kwargs):
        raise MPCError("MPC QP failed: status PIQP_NUMERICS (injected)")

    monkeypatch.setattr(ctl.mpc, "solve", broken)
    _run(plant, ctl, 0.5)
    details = [e.detail for e in ctl.events if e.kind == "mpc_fallback"]
    assert any("last good forces" in d for d in details)
    assert any("static stand QP" in d for d in details)
    # the stand QP still carries the weight
    plan = ctl._plan.forces[0]
    assert plan[:, 2].sum() == pytest.approx(model.mass * 9.81, rel=0.05)
    strict = LocoManipController(model, dataclasses.replace(default_config(), on_mpc_failure="raise"))
    monkeypatch.setattr(strict.mpc, "solve", broken)
    with pytest.raises(MPCError, match="injected"):
        strict.step(KinematicPlant(model).state())


def test_leg_impedance_executor_proxy(model):
    """Proxy fidelity: the executor plans the same primitive, drives only that leg, reports done."""
    from legctl import LegImpedanceExecutor

    cfg = dataclasses.replace(default_config(), **FAST)
    executor = LegImpedanceExecutor(model, cfg)
    plant = KinematicPlant(model)
    state = plant.state()
    assert not executor.manipulate(state, "FL", np.array([0.9, 0.1, -0.2]), np.array([0.1, 0, 0]))
    assert executor.poll_event().kind == "unreachable"
    with pytest.raises(ValueError, match="manipulation leg"):
        executor.manipulate(state, "RR", np.array([0.3, -0.1, -0.2]), np.array([0.1, 0, 0]))
    contact = np.array([0.3, 0.13, -0.2])
    assert executor.manipulate(state, "FL", contact, np.array([0.05, 0.0, 0.0]))
    labels = [s.label for s in executor._traj.segments]
    assert labels[:3] == ["lift", "approach", "touch"] and "push" in labels and labels[-1] == "return"
    q_other = plant.q[3:].copy()
    while not executor.done:
        state = plant.state()
        tau = executor.step(state)
        assert np.all(np.isfinite(tau)) and np.all(np.abs(tau) <= model.torque_limits + 1e-9)
        target = executor.foot_target_base()
        res = model.inverse_kinematics("FL", target, q_init=plant.q, max_iter=5)
        plant.q[0:3] = res.q_leg
        plant.time += cfg.dt
    executor.step(plant.state())
    assert executor.poll_event().kind == "done"
    np.testing.assert_allclose(plant.q[3:], q_other)  # the other legs were never moved


def _reference_one_leg_torques(model, executor, state, leg):
    """The proxy torques composed from the public per-term functions (what the compiled kernel must equal)."""
    from legctl.impedance import clip_torques, impedance_torques, joint_limit_torques

    rot = state.rotation
    kin = model.kinematics(state.q, state.dq, gravity_base=rot.T @ np.array([0.0, 0.0, -9.81]))
    tau = executor.hold_kp * (executor._q_hold - state.q) - executor.hold_kd * state.dq + kin.gravity_torques
    li, sl = model.leg_index(leg), model.leg_joints(leg)
    p_w, v_w = executor._traj.sample(state.time)
    tau[sl] = impedance_torques(kin.jacobians[li], kin.foot_pos[li], kin.foot_vel[li], rot.T @ (p_w - state.base_pos),
                                rot.T @ (v_w - state.base_lin_vel), executor.config.gains, kin.gravity_torques[sl])
    tau += joint_limit_torques(state.q, state.dq, model.joint_lower, model.joint_upper)
    return clip_torques(tau, model.torque_limits)


def test_leg_impedance_step_joints_equals_step_for_a_held_trunk(model):
    """step_joints (joint angles alone, trunk still at the planning pose) gives step()'s torques, and both equal
    the per-term formula (PD hold + impedance + end stops + clip), through lift, push and a joint-limit band."""
    from legctl import LegImpedanceExecutor

    cfg = dataclasses.replace(default_config(), **FAST)
    fast, full = LegImpedanceExecutor(model, cfg), LegImpedanceExecutor(model, cfg)
    with pytest.raises(RuntimeError, match="trunk pose"):
        fast.step_joints(0.0, np.zeros(12), np.zeros(12))
    plant = KinematicPlant(model)
    plant.base_pos[:] = [0.1, -0.05, 0.27]
    plant.yaw = 0.4  # a rotated trunk: the base-frame conversions must use the held pose
    start = plant.state()
    contact, motion = np.array([0.3, 0.13, -0.2]), np.array([0.06, 0.02, 0.0])
    assert fast.manipulate(start, "FL", contact, motion) and full.manipulate(start, "FL", contact, motion)
    rng = np.random.default_rng(0)
    for k, t in enumerate(np.linspace(0.0, fast._traj.duration, 25)):
        q = start.q + rng.normal(0.0, 0.05, 12)
        if k == 10:
            q[2] = model.joint_upper[2] - 0.01  # inside the knee's end-stop band
        dq = rng.normal(0.0, 1.0, 12)
        state = dataclasses.replace(start, time=float(t), q=q, dq=dq)
        expected = _reference_one_leg_torques(model, full, state, "FL")
        np.testing.assert_allclose(full.step(state), expected, atol=1e-9)
        np.testing.assert_allclose(fast.step_joints(t, q, dq), expected, atol=1e-9)
    assert np.any(np.abs(expected) > 0.1)
    with pytest.raises(ValueError, match="finite"):
        fast.step_joints(0.1, np.full(12, np.nan), np.zeros(12))


def test_clearing_path_rises_over_a_high_contact_and_descends_onto_the_target():
    from legctl import clearing_path

    contact = np.array([0.3, 0.07, -0.20])
    start, end = np.array([0.2, 0.13, -0.21]), np.array([0.3, 0.03, -0.20])
    points = clearing_path(start, end, contact, 0.035)
    np.testing.assert_allclose(points, [[0.2, 0.13, -0.165], [0.3, 0.03, -0.165], end])
    # a start already high enough, or clearance 0: straight to the target
    np.testing.assert_allclose(clearing_path(start + [0, 0, 0.1], end, contact, 0.035), [end])
    np.testing.assert_allclose(clearing_path(start, end, contact, 0.0), [end])
    # a target above the clearance height needs no descent
    high_end = np.array([0.3, 0.03, -0.15])
    np.testing.assert_allclose(clearing_path(start, high_end, contact, 0.035), [[0.2, 0.13, -0.165], high_end])


def test_approach_push_segments_run_unbroken_from_the_lift_to_the_hold():
    from legctl import approach_push_segments

    cfg = default_config()
    lift, via, pre = np.array([0.2, 0.13, -0.2]), np.array([0.2, 0.13, -0.16]), np.array([0.28, 0.1, -0.2])
    contact = np.array([0.3, 0.1, -0.2])
    path = [contact, contact + [0.01, 0, 0], contact + [0.01, 0, 0], contact + [0.03, 0, 0]]  # one repeated sample
    segments = approach_push_segments(lift, [via], pre, path, cfg)
    assert [s.label for s in segments] == ["approach", "approach", "touch", "push", "push", "hold"]
    for before, after in zip(segments[:-1], segments[1:], strict=True):  # each starts where the last one ended
        np.testing.assert_allclose(after.start, before.end)
    np.testing.assert_allclose(segments[0].start, lift)
    np.testing.assert_allclose(segments[-1].end, path[-1])
    assert segments[3].duration == pytest.approx(0.01 / cfg.push_speed)
    assert segments[4].duration == pytest.approx(0.02 / cfg.push_speed)
    assert segments[2].duration == cfg.touch_time and segments[-1].duration == cfg.push_hold_time
    assert segments[0].duration >= 0.3  # a short free move still takes the minimum move time


def _approach_samples(trajectory, t0):
    """Foot positions (N, 3) sampled every 5 ms from the end of the lift to the start of the touch."""
    t, bounds = t0, {}
    for seg in trajectory.segments:
        bounds.setdefault(seg.label, [t, t])[1] = t + seg.duration
        t += seg.duration
    times = np.arange(bounds["lift"][1], bounds["touch"][0], 0.005)
    return np.array([trajectory.sample(s)[0] for s in times])


@pytest.mark.parametrize("planner", ["fsm", "proxy"])
def test_approach_to_a_top_edge_contact_stays_above_it_until_over_the_precontact_point(model, planner):
    """A lateral push on the far top edge of a box (contact above the lift height): the foot travels at the
    clearance height over the contact and descends only over the pre-contact point, in both planners; a low
    contact keeps the straight approach."""
    from legctl import LegImpedanceExecutor

    cfg = dataclasses.replace(default_config(), **FAST, approach_clearance=0.035)
    contact_b, motion_b = np.array([0.3, 0.08, -0.19]), np.array([0.0, 0.08, 0.0])
    precontact_b = contact_b - cfg.precontact_offset * np.array([0.0, 1.0, 0.0])
    plant = KinematicPlant(model)

    def plan(contact):
        """Returns the planned foot trajectory and the robot state the contact's base frame belongs to."""
        if planner == "proxy":
            executor = LegImpedanceExecutor(model, cfg)
            state = plant.state()
            assert executor.manipulate(state, "FL", contact, motion_b)
            return executor._traj, state
        ctl = LocoManipController(model, cfg)
        _run(plant, ctl, 0.05)
        state = plant.state()
        assert ctl.manipulate("FL", contact, motion_b)
        _run(plant, ctl, 3.0, until=lambda c: c.fsm_state == "manipulation")
        return ctl._foot_traj, state

    trajectory, state = plan(contact_b)
    to_base = lambda p: state.rotation.T @ (p - state.base_pos)  # noqa: E731
    samples = np.array([to_base(p) for p in _approach_samples(trajectory, trajectory.start_time)])
    # Away from the lifted point and the pre-contact point (it rises and descends there), the foot is high.
    over = ((np.linalg.norm(samples[:, :2] - precontact_b[:2], axis=1) > 1e-3)
            & (np.linalg.norm(samples[:, :2] - samples[0, :2], axis=1) > 1e-3))
    assert over.sum() > 10 and np.all(samples[over, 2] >= contact_b[2] + cfg.approach_clearance - 2e-3)
    np.testing.assert_allclose(samples[-1], precontact_b, atol=2e-3)
    labels = [s.label for s in trajectory.segments]
    assert labels.count("approach") == 3  # rise, across, descend
    if planner == "proxy":
        assert labels.count("return") >= 2  # home at the clearance height, then down onto the lifted point

    low = contact_b - np.array([0.0, 0.0, 0.06])
    trajectory, _ = plan(low)
    assert [s.label for s in trajectory.segments].count("approach") == 1
    # the default (0) keeps the straight approach for the high contact too
    cfg = dataclasses.replace(cfg, approach_clearance=0.0)
    trajectory, _ = plan(contact_b)
    assert [s.label for s in trajectory.segments].count("approach") == 1


def test_leg_impedance_executor_reports_its_phase_in_path_order(model):
    """The proxy executor's phase follows its foot path (as the FSM's does) and is '' once finished, so that a
    caller can time each part of a primitive without reading the plan."""
    from legctl import LegImpedanceExecutor

    executor = LegImpedanceExecutor(model, dataclasses.replace(default_config(), **FAST))
    assert executor.phase == ""  # idle
    state = KinematicPlant(model).state()
    assert executor.manipulate(state, "FL", np.array([0.3, 0.08, -0.2]), np.array([0.06, 0.0, 0.0]))
    seen = []
    for t in np.arange(state.time, state.time + 30.0, 0.01):
        executor.step_joints(t, state.q, np.zeros(12))
        if not seen or seen[-1] != executor.phase:
            seen.append(executor.phase)
        if executor.done:
            break
    assert seen == ["lift", "approach", "touch", "push", "hold", "retract", "return", ""]


def test_a_replaced_config_sets_the_stiffness_of_the_next_push(model):
    """The FSM reads the manipulating foot's gains from `config` every tick: a controller whose config is replaced
    with 900 N/m before a push commands the same torques as one built with 900 N/m, and others than at 450."""
    def torques(build_kp, push_kp):
        config = dataclasses.replace(default_config(), **FAST, gains=ImpedanceGains(kp=(build_kp,) * 3))
        ctl = LocoManipController(model, config)
        plant = KinematicPlant(model)
        plant.track_feet = False  # the foot stays behind its target: the impedance force shows in the torques
        _run(plant, ctl, 0.1)
        ctl.config = dataclasses.replace(ctl.config, gains=ImpedanceGains(kp=(push_kp,) * 3))
        hip = model.hip_positions[0]
        assert ctl.manipulate("FL", np.array([hip[0] + 0.1, 0.13, -0.2]), np.array([0.06, 0.0, 0.0]))
        return np.array([plant.step(ctl) for _ in range(600)])

    replaced, built, paper = torques(450.0, 900.0), torques(900.0, 900.0), torques(450.0, 450.0)
    np.testing.assert_array_equal(replaced, built)
    assert np.abs(replaced - paper).max() > 1.0  # N m: the stiffness is felt during the manipulation
    with pytest.raises(ValueError, match="fixed at construction"):
        LocoManipController(model).config = dataclasses.replace(default_config(), dt=0.002)
