"""The one Go1 description and its two generated files."""

import numpy as np
import pytest

import legsim
from legsim import FOOT_NAMES, GO1, JOINT_NAMES, LEG_NAMES
from legsim.generate import generate_mjcf, generate_urdf


def test_names_follow_unitree_convention():
    assert LEG_NAMES == ("FL", "FR", "RL", "RR")
    assert JOINT_NAMES[:3] == ("FL_hip_joint", "FL_thigh_joint", "FL_calf_joint")
    assert len(JOINT_NAMES) == 12 and len(set(JOINT_NAMES)) == 12
    assert FOOT_NAMES == ("FL_foot", "FR_foot", "RL_foot", "RR_foot")


def test_shipped_assets_equal_fresh_generation():
    assert legsim.urdf_path().read_text() == generate_urdf(GO1)
    assert legsim.mjcf_path().read_text() == generate_mjcf(GO1)


def test_limits_and_mass_match_reference_figures():
    assert GO1.mass == pytest.approx(12.74, abs=0.02)
    np.testing.assert_allclose(GO1.torque_limits, np.tile([23.7, 23.7, 35.55], 4))
    np.testing.assert_allclose(GO1.joint_lower, np.tile([-0.863, -0.686, -2.818], 4))
    np.testing.assert_allclose(GO1.joint_upper, np.tile([0.863, 4.501, -0.888], 4))
    for link in GO1.links:
        eig = np.linalg.eigvalsh(link.inertial.inertia_matrix)
        assert np.all(eig > 0), link.name
        # Triangle inequality of principal moments: a physically valid rigid body.
        assert eig[0] + eig[1] >= eig[2] * (1 - 1e-9), link.name


def test_standing_foot_is_0265_under_hip():
    for leg in LEG_NAMES:
        rel = GO1.foot_position_leg(leg, GO1.standing_leg_q) - GO1.hip_position(leg)
        assert rel[2] == pytest.approx(-0.265, abs=0.001)
        assert abs(rel[0]) < 1e-9


def test_mjcf_loads_in_mujoco_with_same_kinematics():
    mujoco = pytest.importorskip("mujoco")
    model = mujoco.MjModel.from_xml_path(str(legsim.mjcf_path()))
    data = mujoco.MjData(model)
    assert model.nu == 12 and model.nq == 19
    assert sum(model.body_mass) == pytest.approx(GO1.mass)
    data.qpos[3] = 1.0
    data.qpos[7:] = GO1.standing_q
    mujoco.mj_kinematics(model, data)
    for leg in LEG_NAMES:
        foot = data.site_xpos[model.site(f"{leg}_foot").id]
        np.testing.assert_allclose(foot, GO1.foot_position_leg(leg, GO1.standing_leg_q), atol=1e-9)


def test_urdf_loads_in_pinocchio_with_same_kinematics():
    pin = pytest.importorskip("pinocchio")
    model = pin.buildModelFromUrdf(str(legsim.urdf_path()), pin.JointModelFreeFlyer())
    data = model.createData()
    assert [model.names[i] for i in range(2, model.njoints)] == list(JOINT_NAMES)
    assert pin.computeTotalMass(model) == pytest.approx(GO1.mass)
    q = pin.neutral(model)
    q[7:] = GO1.standing_q
    pin.framesForwardKinematics(model, data, q)
    for leg in LEG_NAMES:
        foot = data.oMf[model.getFrameId(f"{leg}_foot")].translation
        np.testing.assert_allclose(foot, GO1.foot_position_leg(leg, GO1.standing_leg_q), atol=1e-9)


def test_urdf_loads_in_pybullet():
    pybullet = pytest.importorskip("pybullet")
    cid = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(str(legsim.urdf_path()), flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
                                 physicsClientId=cid)
        names = [pybullet.getJointInfo(body, j, physicsClientId=cid)[1].decode()
                 for j in range(pybullet.getNumJoints(body, physicsClientId=cid))]
        assert [n for n in names if not n.endswith("_foot_fixed")] == list(JOINT_NAMES)
        masses = [pybullet.getDynamicsInfo(body, j, physicsClientId=cid)[0] for j in range(-1, len(names))]
        assert sum(masses) == pytest.approx(GO1.mass)
    finally:
        pybullet.disconnect(cid)


def test_leg_ik_inverts_forward_kinematics():
    rng = np.random.default_rng(0)
    for leg in LEG_NAMES:
        for _ in range(50):
            q = np.array([rng.uniform(-0.5, 0.5), rng.uniform(-0.3, 1.8), rng.uniform(-2.6, -0.95)])
            np.testing.assert_allclose(GO1.leg_ik(leg, GO1.foot_position_leg(leg, q)), q, atol=1e-7)
    with pytest.raises(ValueError, match="out of reach"):
        GO1.leg_ik("FL", [0.8, 0.1, -0.2])


def test_urdf_loads_in_placo_with_foot_frames():
    placo = pytest.importorskip("placo")  # legctl's kinematics library (not a legsim dependency)
    robot = placo.RobotWrapper(str(legsim.urdf_path()))
    assert list(robot.joint_names()) == list(JOINT_NAMES)
    for leg in LEG_NAMES:
        robot.set_joint(f"{leg}_hip_joint", 0.0)
        robot.set_joint(f"{leg}_thigh_joint", 0.9)
        robot.set_joint(f"{leg}_calf_joint", -1.8)
    robot.update_kinematics()
    trunk = robot.get_T_world_frame("trunk")
    for leg in LEG_NAMES:
        foot = robot.get_T_world_frame(f"{leg}_foot")
        rel = np.linalg.inv(trunk) @ foot
        np.testing.assert_allclose(rel[:3, 3], GO1.foot_position_leg(leg, GO1.standing_leg_q), atol=1e-9)
