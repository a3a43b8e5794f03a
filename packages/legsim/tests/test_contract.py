"""One contract battery, run on both simulator backends."""

import copy
import dataclasses

import numpy as np
import pytest

import legsim
from legsim import GO1, DepthNoise
from legsim.robot import quat_to_matrix

BACKENDS = ["mujoco", "pybullet"]
KP, KD = 60.0, 2.0


def pd(state, q_des=None):
    q_des = GO1.standing_q if q_des is None else q_des
    return KP * (q_des - state.q) - KD * state.dq


def run(sim, steps, push_at=None):
    states = []
    for i in range(steps):
        if push_at is not None and i == push_at:
            sim.apply_base_force([30.0, -10.0, 0.0], 0.05)
        sim.step(pd(sim.state()))
        states.append(sim.state())
    return states


def assert_same_states(a, b):
    """Asserts two state sequences equal, field by field, bit for bit."""
    for sa, sb in zip(a, b, strict=True):
        for field in dataclasses.fields(sa):
            np.testing.assert_array_equal(getattr(sa, field.name), getattr(sb, field.name))


@pytest.fixture(scope="module", params=BACKENDS)
def sim(request):
    simulator = legsim.make(request.param, "box", seed=3)
    yield simulator
    simulator.close()


@pytest.fixture(autouse=True)
def _fresh(sim):
    sim.reset(3)
    yield


def test_state_has_documented_shapes_and_is_finite(sim):
    s = sim.state()
    shapes = dict(base_pos=(3,), base_quat=(4,), base_lin_vel=(3,), base_ang_vel=(3,), q=(12,), dq=(12,),
                  foot_contact=(4,), foot_force=(4, 3), imu_acc=(3,), imu_gyro=(3,), imu_quat=(4,))
    for name, shape in shapes.items():
        value = getattr(s, name)
        assert value.shape == shape, name
        assert np.all(np.isfinite(value)), name
    assert s.foot_contact.dtype == bool
    assert s.base_pos.dtype == np.float64 and s.q.dtype == np.float64
    assert s.time == 0.0
    np.testing.assert_allclose(s.q, GO1.standing_q)


def test_pd_stand_stays_up_with_weight_on_four_feet(sim):
    states = run(sim, 1000)
    s = states[-1]
    assert s.time == pytest.approx(1.0)
    assert 0.25 < s.base_pos[2] < 0.30
    assert s.foot_contact.all()
    assert s.foot_force[:, 2].sum() == pytest.approx(GO1.mass * 9.81, rel=0.03)
    assert np.all(np.isfinite(np.concatenate([x.q for x in states])))
    # IMU: a robot (nearly) at rest measures the specific force +g, mostly along base z.
    assert np.linalg.norm(s.imu_acc) == pytest.approx(9.81, abs=0.1)
    assert s.imu_acc[2] > 9.6
    np.testing.assert_allclose(s.imu_quat, s.base_quat)


def test_imu_of_a_held_tilted_trunk_is_gravity_in_base_frame(sim):
    roll = 0.3
    quat = np.array([np.cos(roll / 2), np.sin(roll / 2), 0.0, 0.0])
    sim.hold_base(legsim.pose_matrix([0.0, 0.0, 0.6], quat))
    for _ in range(5):
        sim.step(np.zeros(12))
    s = sim.state()
    np.testing.assert_allclose(s.imu_acc, [0.0, 9.81 * np.sin(roll), 9.81 * np.cos(roll)], atol=1e-6)
    np.testing.assert_allclose(s.imu_gyro, 0.0, atol=1e-9)


def test_same_seed_gives_same_trajectory(sim):
    other = legsim.make(sim.backend, "box", seed=3)
    try:
        a = run(sim, 150, push_at=20)
        b = run(other, 150, push_at=20)
        assert_same_states(a, b)
        np.testing.assert_array_equal(sim.object_pose("box"), other.object_pose("box"))
    finally:
        other.close()


def test_reset_restores_initial_state_and_replays_exactly(sim):
    first = sim.state()
    box0 = sim.object_pose("box")
    a = run(sim, 100, push_at=10)
    assert not np.allclose(a[-1].base_pos, first.base_pos)
    again = sim.reset()
    for field in dataclasses.fields(first):
        np.testing.assert_array_equal(getattr(again, field.name), getattr(first, field.name))
    np.testing.assert_array_equal(sim.object_pose("box"), box0)
    b = run(sim, 100, push_at=10)
    np.testing.assert_array_equal(a[-1].q, b[-1].q)


def test_a_copy_mid_run_replays_its_original_and_is_independent(sim):
    run(sim, 60, push_at=10)
    if sim.backend == "pybullet":
        with pytest.raises(TypeError, match="PybulletSimulator cannot be copied"):
            copy.deepcopy(sim)
        return
    twin = copy.deepcopy(sim)
    try:
        a = run(sim, 80, push_at=5)
        b = run(twin, 80, push_at=5)
        assert_same_states(a, b)
        np.testing.assert_array_equal(sim.object_pose("box"), twin.object_pose("box"))
        # Stepping or moving things in the copy leaves the original as it was.
        before, box_before = sim.state(), sim.object_pose("box")
        run(twin, 40, push_at=0)
        moved = twin.object_pose("box")
        moved[0, 3] += 0.05
        twin.set_object_pose("box", moved)
        assert_same_states([sim.state()], [before])
        np.testing.assert_array_equal(sim.object_pose("box"), box_before)
        # The copy renders with its own renderers, where its box now is.
        np.testing.assert_array_equal(twin.capture("head").points_of("box").shape[1:], (3,))
        assert not np.allclose(twin.capture("head").points_of("box").mean(axis=0),
                               sim.capture("head").points_of("box").mean(axis=0), atol=0.02)
    finally:
        twin.close()


def test_returned_arrays_are_not_shared(sim):
    s = sim.state()
    s.q[:] = 99.0
    s.base_pos[:] = 99.0
    s.foot_force[:] = 99.0
    fresh = sim.state()
    assert not np.any(fresh.q == 99.0) and not np.any(fresh.base_pos == 99.0)
    T = sim.object_pose("box")
    T[:3, 3] = 99.0
    assert not np.any(sim.object_pose("box")[:3, 3] == 99.0)
    tau = np.full(12, 1.0)
    sim.step(tau)
    tau[:] = 1e6
    assert np.all(sim.last_torques == 1.0)


def test_joint_state_equals_state_and_is_not_shared(sim):
    sim.step(np.full(12, 0.5))  # moving joints: dq is not all zero
    q, dq = sim.joint_state()
    state = sim.state()
    np.testing.assert_array_equal(q, state.q)
    np.testing.assert_array_equal(dq, state.dq)
    assert q.shape == dq.shape == (12,) and np.any(dq != 0.0)
    q[:] = 99.0
    dq[:] = 99.0
    q2, dq2 = sim.joint_state()
    assert not np.any(q2 == 99.0) and not np.any(dq2 == 99.0)


def test_torques_are_clipped_to_limits(sim):
    sim.step(np.full(12, 1e3))
    np.testing.assert_allclose(sim.last_torques, GO1.torque_limits)
    sim.step(np.full(12, -1e3))
    np.testing.assert_allclose(sim.last_torques, -GO1.torque_limits)


@pytest.mark.parametrize(
    "torques, message",
    [(np.zeros(11), "shape"), (np.zeros((12, 1)), "shape"), (np.r_[np.zeros(11), np.nan], "NaN"),
     (np.r_[np.zeros(11), np.inf], "NaN")],
)
def test_bad_torques_raise_clear_errors(sim, torques, message):
    with pytest.raises(ValueError, match=message):
        sim.step(torques)


def test_unknown_names_raise_clear_errors(sim):
    with pytest.raises(KeyError, match="unknown object 'nope'"):
        sim.object_pose("nope")
    with pytest.raises(KeyError, match="unknown object"):
        sim.set_object_pose("nope", np.eye(4))
    with pytest.raises(KeyError, match="unknown camera 'tail'"):
        sim.capture("tail")
    with pytest.raises(ValueError, match="NaN"):
        sim.set_object_pose("box", np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match=r"\(4, 4\)"):
        sim.set_object_pose("box", np.eye(3))
    with pytest.raises(ValueError, match="q must have shape"):
        sim.set_robot_state([0, 0, 0.3], [1, 0, 0, 0], np.zeros(5))


def test_unknown_backend_and_scene_raise():
    with pytest.raises(ValueError, match="unknown backend 'gazebo'"):
        legsim.make("gazebo")
    with pytest.raises(ValueError, match="unknown scene"):
        legsim.make("mujoco", "moon")


def test_set_robot_state_places_the_robot(sim):
    q = GO1.standing_q + 0.1
    quat = np.array([np.cos(0.2), 0.0, 0.0, np.sin(0.2)])
    sim.set_robot_state([0.1, -0.2, 0.4], quat, q, dq=np.full(12, 0.5), base_lin_vel=[0.3, 0, 0],
                        base_ang_vel=[0, 0, 0.7])
    s = sim.state()
    np.testing.assert_allclose(s.base_pos, [0.1, -0.2, 0.4], atol=1e-7)
    np.testing.assert_allclose(s.base_quat, quat, atol=1e-7)
    np.testing.assert_allclose(s.q, q, atol=1e-7)
    np.testing.assert_allclose(s.dq, 0.5, atol=1e-7)
    np.testing.assert_allclose(s.base_lin_vel, [0.3, 0, 0], atol=1e-7)
    np.testing.assert_allclose(s.base_ang_vel, [0, 0, 0.7], atol=1e-7)


def test_object_pose_roundtrip(sim):
    T = np.eye(4)
    c, s = np.cos(0.5), np.sin(0.5)
    T[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    T[:3, 3] = [0.5, 0.1, 0.03]
    sim.set_object_pose("box", T)
    np.testing.assert_allclose(sim.object_pose("box"), T, atol=1e-7)
    lin, ang = sim.object_velocity("box")
    np.testing.assert_allclose(np.r_[lin, ang], 0.0, atol=1e-12)


def test_hold_base_keeps_trunk_fixed_while_legs_move(sim):
    T = legsim.pose_matrix([0.0, 0.0, 0.5], [1.0, 0.0, 0.0, 0.0])
    sim.hold_base(T)
    assert sim.base_held
    q_des = GO1.standing_q.copy()
    q_des[1] += 0.5  # FL hip flexes
    for _ in range(300):
        sim.step(pd(sim.state(), q_des))
    s = sim.state()
    np.testing.assert_allclose(s.base_pos, [0.0, 0.0, 0.5], atol=1e-9)
    np.testing.assert_allclose(s.base_lin_vel, 0.0, atol=1e-9)
    assert s.q[1] == pytest.approx(q_des[1], abs=0.03)
    sim.release_base()
    assert not sim.base_held
    for _ in range(50):
        sim.step(pd(sim.state()))
    assert sim.state().base_pos[2] < 0.49  # falls once released


def test_apply_base_force_pushes_the_trunk(sim):
    sim.apply_base_force([60.0, 0.0, 0.0], 0.1)
    for _ in range(150):
        sim.step(pd(sim.state()))
    pushed = sim.state()
    sim.reset()
    for _ in range(150):
        sim.step(pd(sim.state()))
    still = sim.state()
    assert pushed.base_pos[0] - still.base_pos[0] > 0.01
    with pytest.raises(ValueError, match="force"):
        sim.apply_base_force([1.0, 2.0], 0.1)


def test_capture_labels_and_base_frame_cloud(sim):
    frame = sim.capture("head")
    cam = legsim.HEAD_CAMERA
    assert frame.depth.shape == (cam.height, cam.width) and frame.depth.dtype == np.float32
    assert frame.segmentation.shape == (cam.height, cam.width) and frame.segmentation.dtype == np.int32
    assert set(frame.label_names.values()) == {"ground", "robot", "box"}
    assert frame.points.dtype == np.float32 and frame.points.shape[1] == 3
    assert len(frame.points) == len(frame.point_labels)
    np.testing.assert_allclose(frame.camera_pose_base, sim.camera_pose_base("head"))
    box = frame.points_of("box")
    assert len(box) > 1000  # an 8 cm box at 0.45 m
    # Every box point lies on the box: map it into the box frame and compare with the half sizes.
    T_world_base = legsim.pose_matrix(sim.state().base_pos, sim.state().base_quat)
    T_box_base = np.linalg.inv(sim.object_pose("box")) @ T_world_base
    local = box @ T_box_base[:3, :3].T + T_box_base[:3, 3]
    assert np.all(np.abs(local) <= np.array([0.04, 0.04, 0.03]) + 0.003)
    ground = frame.points_of("ground")
    world_z = ground @ T_world_base[2, :3] + T_world_base[2, 3]
    np.testing.assert_allclose(world_z, 0.0, atol=2e-3)


def test_capture_noise_is_seeded(sim):
    noise = DepthNoise(depth_std_m=0.003, dropout=0.1)
    clean = sim.capture()
    sim.reset(11)
    a = sim.capture(noise=noise)
    sim.reset(11)
    b = sim.capture(noise=noise)
    np.testing.assert_array_equal(a.depth, b.depth)
    dropped = (a.depth == 0).mean()
    assert 0.07 < dropped < 0.13
    kept = (a.depth > 0) & (clean.depth > 0)
    assert 0.002 < np.std(a.depth[kept] - clean.depth[kept]) < 0.004
    with pytest.raises(TypeError, match="DepthNoise"):
        sim.capture(noise=0.01)


def test_render_returns_rgb(sim):
    image = sim.render(160, 120)
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    assert image.std() > 5  # not a blank frame


def test_robot_contact_force_balances_the_pushed_box(sim):
    """The robot's force on a box it pushes, plus gravity and ground contact, moves the box."""
    from legsim import crosscheck as cc

    pusher = legsim.make(sim.backend, cc.proxy_push_scene())
    try:
        pusher.hold_base()
        q_des = GO1.standing_q.copy()
        peak = np.zeros(3)
        assert np.all(pusher.robot_contact_force("box") == 0.0)
        for i in range(1300):
            q_des[0:3] = GO1.leg_ik("FL", cc.push_foot_path(i * pusher.dt))
            pusher.step(pd(pusher.state(), q_des))
            force = pusher.robot_contact_force("box")
            if force[0] > peak[0]:
                peak = force
        assert peak[0] > 5.0  # the foot pushes the box forward (+x) ...
        assert peak[2] <= 0.5  # ... and, riding above its centre, never lifts it
        with pytest.raises(KeyError, match="unknown object"):
            pusher.robot_contact_force("nope")
    finally:
        pusher.close()


def test_simulators_satisfy_the_protocol(sim):
    assert isinstance(sim, legsim.Simulator)


def test_velocity_frames_in_free_flight(sim):
    """base_lin_vel is world-frame, base_ang_vel base-frame: check against the motion they cause."""
    yaw = np.pi / 2
    quat = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])  # base x axis = world y axis
    sim.set_robot_state([0.0, 0.0, 3.0], quat, GO1.standing_q, base_lin_vel=[1.0, 0.0, 0.0],
                        base_ang_vel=[0.5, 0.0, 0.0])
    steps = 40
    for _ in range(steps):
        sim.step(pd(sim.state()))
    s = sim.state()
    t = steps * sim.dt
    # The trunk origin is not the COM, so rotation adds a little motion; gravity acts on z.
    np.testing.assert_allclose(s.base_pos[:2], [t * 1.0, 0.0], atol=0.005)
    R0 = legsim.robot.quat_to_matrix(quat)
    rel = R0.T @ legsim.robot.quat_to_matrix(s.base_quat)  # rotation since start, in the base frame
    angle = np.arctan2(rel[2, 1], rel[1, 1])  # about base x
    assert angle == pytest.approx(0.5 * t, rel=0.1)
    assert abs(rel[0, 2]) < 0.1 * 0.5 * t and abs(rel[1, 0]) < 0.1 * 0.5 * t


# ---------------------------------------------------------------------- held trunk: fixed-base dynamics
class _FixedBaseModel:
    """Joint-space inertia and gravity torques of the Go1 with its trunk fixed in space: the joint rows of
    MuJoCo's floating-base equations at rest (zero base acceleration)."""

    def __init__(self):
        self._ref = legsim.make("mujoco", "flat")

    def at(self, q) -> tuple[np.ndarray, np.ndarray]:
        """(inertia (12, 12), gravity torques (12,)) at joint angles ``q`` (12,)."""
        import mujoco

        self._ref.set_robot_state([0.0, 0.0, 0.5], [1.0, 0.0, 0.0, 0.0], q)
        M = np.zeros((self._ref.model.nv, self._ref.model.nv))
        mujoco.mj_fullM(self._ref.model, self._ref.data, M)
        return M[6:18, 6:18].copy(), self._ref.data.qfrc_bias[6:18].copy()

    def close(self):
        self._ref.close()


@pytest.fixture(scope="module")
def fixed_base():
    model = _FixedBaseModel()
    yield model
    model.close()


def test_held_trunk_gives_the_joint_accelerations_of_a_fixed_base_robot(sim, fixed_base):
    """One step from rest: the joints accelerate as M_jj^-1 (tau - g), not as on a recoiling, falling trunk
    (snapping the trunk back after a free step got the FL abduction acceleration 29 % wrong)."""
    q0 = GO1.standing_q.copy()
    q0[0:3] = [0.1, 0.5, -1.2]
    tau = np.zeros(12)
    tau[0:3] = [2.0, -3.0, 4.0]
    M, gravity = fixed_base.at(q0)
    expected = np.linalg.solve(M, tau - gravity)
    sim.set_robot_state([0.0, 0.0, 0.5], [1.0, 0.0, 0.0, 0.0], q0)
    sim.hold_base()
    sim.step(tau)
    measured = sim.state().dq / sim.dt
    assert np.linalg.norm(measured - expected) < 2e-3 * np.linalg.norm(expected)


def _foot_jacobian(leg, q_leg, eps=1e-6):
    J = np.empty((3, 3))
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = eps
        J[:, k] = (GO1.foot_position_leg(leg, q_leg + dq) - GO1.foot_position_leg(leg, q_leg - dq)) / (2 * eps)
    return J


def test_held_trunk_leg_tracks_under_cartesian_impedance_and_trunk_stays_put(sim, fixed_base):
    """Trunk held at a standing pose, three feet on the ground under joint PD, FL under a Cartesian impedance
    law (Kp 450 N/m, Kd 10 N s/m, gravity feed-forward) tracing a 4 cm, 1 Hz loop: small error, and over 2 s
    of that motion the weld alone (no post-step snap) keeps the trunk within 1e-4 m and 1e-4 rad."""
    kp, kd = 450.0, 10.0
    T = legsim.pose_matrix([0.02, 0.0, 0.28], [1.0, 0.0, 0.0, 0.0])
    sim.set_robot_state(T[:3, 3], [1.0, 0.0, 0.0, 0.0], GO1.standing_q)
    sim.hold_base(T)
    sim._snap_held_base = False  # measure the constraint itself
    try:
        centre = GO1.foot_position_leg("FL", GO1.standing_q[0:3]) + np.array([0.04, 0.0, 0.08])
        errors, max_shift, max_turn = [], 0.0, 0.0
        w = 2 * np.pi * 1.0
        for i in range(2000):
            s = sim.state()
            t = s.time
            target = centre + 0.04 * np.array([np.cos(w * t) - 1.0, 0.5 * np.sin(w * t), np.sin(w * t)])
            target_vel = 0.04 * w * np.array([-np.sin(w * t), 0.5 * np.cos(w * t), np.cos(w * t)])
            q_leg, dq_leg = s.q[0:3], s.dq[0:3]
            J = _foot_jacobian("FL", q_leg)
            foot = GO1.foot_position_leg("FL", q_leg)
            if i >= 500:  # after the initial transient from the standing foot position
                errors.append(np.linalg.norm(foot - target))
            tau = pd(s)
            _, gravity = fixed_base.at(s.q)  # both trunks level: the same gravity torques
            tau[0:3] = J.T @ (kp * (target - foot) + kd * (target_vel - J @ dq_leg)) + gravity[0:3]
            sim.step(tau)
            s = sim.state()
            max_shift = max(max_shift, np.linalg.norm(s.base_pos - T[:3, 3]))
            R = quat_to_matrix(s.base_quat)
            max_turn = max(max_turn, np.arccos(np.clip((np.trace(T[:3, :3].T @ R) - 1) / 2, -1, 1)))
        rms = float(np.sqrt(np.mean(np.square(errors))))
        print(f"{sim.backend}: FL rms {rms * 1e3:.2f} mm, trunk drift {max_shift:.2e} m, {max_turn:.2e} rad")
        assert rms < 4e-3, rms
        assert max_shift < 1e-4 and max_turn < 1e-4, (max_shift, max_turn)
        assert sim.state().foot_contact[1:].all()  # the other feet stayed on the ground
    finally:
        sim._snap_held_base = True
    sim.release_base()
    assert not sim.base_held
