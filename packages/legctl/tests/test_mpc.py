import numpy as np
import pytest

from legctl import ConvexMPC, MPCConfig, MPCError, StandQPConfig, solve_stand_qp
from legctl.mpc import GRAVITY

MASS = 12.75
INERTIA = np.diag([0.127, 0.394, 0.423])
FEET = np.array([[0.19, 0.13, -0.27], [0.19, -0.13, -0.27], [-0.19, 0.13, -0.27], [-0.19, -0.13, -0.27]])


def _wrench(forces, feet):
    return forces.sum(axis=0), np.cross(feet, forces).sum(axis=0)


def _assert_friction(forces, mu, contact):
    for leg in range(4):
        f = forces[leg]
        if contact[leg]:
            assert abs(f[0]) <= mu * f[2] + 1e-6 and abs(f[1]) <= mu * f[2] + 1e-6
        else:
            assert np.all(f == 0.0)


@pytest.mark.parametrize("contact", [[1, 1, 1, 1], [0, 1, 1, 1], [1, 0, 1, 1]])
def test_stand_qp_balances_gravity(contact):
    contact = np.array(contact, bool)
    # CoM inside the support triangle so static balance is possible with three feet
    com_offset = np.array([-0.05, 0.04 if not contact[1] else -0.04, 0.0]) if not contact.all() else np.zeros(3)
    feet = FEET - com_offset
    sol = solve_stand_qp(MASS, feet, contact)
    force, moment = _wrench(sol.forces, feet)
    np.testing.assert_allclose(force, [0.0, 0.0, MASS * GRAVITY], atol=1e-3)
    np.testing.assert_allclose(moment, 0.0, atol=1e-3)
    _assert_friction(sol.forces, StandQPConfig().friction, contact)
    assert np.all(sol.forces[contact, 2] >= StandQPConfig().fz_min - 1e-6)


def test_stand_qp_with_acceleration_and_friction_limit():
    sol = solve_stand_qp(MASS, FEET, np.ones(4, bool), accel=np.array([20.0, 0.0, 0.0]))
    force, _ = _wrench(sol.forces, FEET)
    # 20 m/s^2 forward would need mu > 2: the pyramid caps the tangential force
    assert force[0] <= StandQPConfig().friction * force[2] + 1e-6
    _assert_friction(sol.forces, StandQPConfig().friction, np.ones(4, bool))


def test_stand_qp_bad_input():
    with pytest.raises(MPCError, match="no foot"):
        solve_stand_qp(MASS, FEET, np.zeros(4, bool))
    with pytest.raises(ValueError, match="finite"):
        solve_stand_qp(MASS, FEET * np.nan, np.ones(4, bool))


def _x0(height=0.27):
    x0 = np.zeros(13)
    x0[5] = height
    x0[12] = GRAVITY
    return x0


@pytest.mark.parametrize("blocking", [1, 2])
@pytest.mark.parametrize("schedule_name", ["stand", "three_leg", "trot"])
def test_mpc_forces_respect_schedule_and_cone(blocking, schedule_name):
    cfg = MPCConfig(input_blocking=blocking)
    mpc = ConvexMPC(MASS, INERTIA, cfg)
    n = cfg.horizon
    if schedule_name == "stand":
        schedule = np.ones((n, 4), bool)
        feet = FEET
    elif schedule_name == "three_leg":
        schedule = np.tile([False, True, True, True], (n, 1))
        feet = FEET - np.array([-0.05, -0.04, 0.0])
    else:
        schedule = np.array([[1, 0, 0, 1]] * (n // 2) + [[0, 1, 1, 0]] * (n - n // 2), bool)
        feet = FEET
    x_ref = np.tile(_x0(0.28), (n, 1))
    sol = mpc.solve(_x0(0.27), x_ref, feet, schedule)
    assert sol.forces.shape == (n, 4, 3) and np.all(np.isfinite(sol.forces))
    for k in range(n):
        _assert_friction(sol.forces[k], cfg.friction, schedule[k])
        assert np.all(sol.forces[k][schedule[k], 2] >= cfg.fz_min - 1e-6)
        assert np.all(sol.forces[k][schedule[k], 2] <= cfg.fz_max + 1e-6)
    # the body is lifted towards the 0.28 m reference: total vertical force exceeds weight at first
    assert sol.first_forces[:, 2].sum() > MASS * GRAVITY
    expected_vars = 3 * sum(int(schedule[b0].sum()) for b0, _ in mpc._blocks(schedule))
    assert sol.n_variables == expected_vars


def test_mpc_tracks_reference_in_prediction():
    mpc = ConvexMPC(MASS, INERTIA)
    n = mpc.config.horizon
    x_ref = np.tile(_x0(0.27), (n, 1))
    x_ref[:, 3] = 0.02  # 2 cm forward
    sol = mpc.solve(_x0(0.27), x_ref, FEET, np.ones((n, 4), bool))
    assert sol.predicted_states[-1, 3] > 0.01
    assert abs(sol.predicted_states[-1, 5] - 0.27) < 0.01
    force, moment = _wrench(sol.first_forces, FEET)
    assert force[0] > 0  # pushes the body forward


def test_mpc_prediction_matches_dynamics():
    mpc = ConvexMPC(MASS, INERTIA)
    n = mpc.config.horizon
    sol = mpc.solve(_x0(), np.tile(_x0(0.29), (n, 1)), FEET, np.ones((n, 4), bool))
    x = _x0()
    for k in range(n):
        ad, bd = mpc.discrete_dynamics(0.0, FEET)
        x = ad @ x + bd @ sol.forces[k].reshape(-1)
        np.testing.assert_allclose(x, sol.predicted_states[k], atol=1e-9)


def test_mpc_failure_raises_instead_of_returning_garbage():
    mpc = ConvexMPC(MASS, INERTIA, MPCConfig(max_iter=1))
    n = mpc.config.horizon
    with pytest.raises(MPCError, match="failed"):
        mpc.solve(_x0(), np.tile(_x0(0.3), (n, 1)), FEET, np.ones((n, 4), bool))
    good = ConvexMPC(MASS, INERTIA)
    with pytest.raises(MPCError, match="no foot"):
        good.solve(_x0(), np.tile(_x0(), (n, 1)), FEET, np.zeros((n, 4), bool))
    with pytest.raises(ValueError, match="x0"):
        good.solve(_x0() * np.nan, np.tile(_x0(), (n, 1)), FEET, np.ones((n, 4), bool))
    with pytest.raises(ValueError, match="schedule"):
        good.solve(_x0(), np.tile(_x0(), (n, 1)), FEET, np.ones((n - 1, 4), bool))


def test_mpc_config_validation():
    with pytest.raises(ValueError, match="weights"):
        MPCConfig(weights=(1.0,) * 12)
    with pytest.raises(ValueError):
        ConvexMPC(-1.0, INERTIA)
    with pytest.raises(ValueError, match="positive definite"):
        ConvexMPC(MASS, -INERTIA)


@pytest.mark.parametrize("blocking", [1, 2, 3])
def test_constant_and_per_step_feet_agree(blocking):
    """The closed-form condensed path (constant feet) equals the general per-step path."""
    mpc = ConvexMPC(MASS, INERTIA, MPCConfig(input_blocking=blocking))
    n = mpc.config.horizon
    x0 = _x0()
    x0[2], x0[9], x0[6] = 0.4, 0.1, 0.2
    schedule = np.array([[1, 0, 0, 1]] * 3 + [[1, 1, 1, 1]] * 2 + [[0, 1, 1, 0]] * (n - 5), bool)
    a = mpc.solve(x0, np.tile(_x0(0.28), (n, 1)), FEET, schedule)
    b = mpc.solve(x0, np.tile(_x0(0.28), (n, 1)), np.tile(FEET, (n, 1, 1)), schedule)
    np.testing.assert_allclose(a.forces, b.forces, atol=1e-6)
    np.testing.assert_allclose(a.predicted_states, b.predicted_states, atol=1e-9)


def test_external_force_enters_the_prediction_and_is_counteracted():
    mpc = ConvexMPC(MASS, INERTIA)
    n = mpc.config.horizon
    push = np.array([-40.0, 0.0, 0.0])  # an object pushing the front foot backwards
    point = FEET[0] + np.array([0.1, 0.0, 0.05])
    sol = mpc.solve(_x0(), np.tile(_x0(), (n, 1)), FEET, np.ones((n, 4), bool), external_force=push,
                    external_point=point)
    # the prediction integrates the same discrete dynamics with the disturbance added
    x = _x0()
    d = mpc._input_matrix(0.0, np.array([[point, point, point, point]]))[0][:, 0:3] @ push
    for k in range(n):
        ad, bd = mpc.discrete_dynamics(0.0, FEET)
        x = ad @ x + bd @ sol.forces[k].reshape(-1) + d
        np.testing.assert_allclose(x, sol.predicted_states[k], atol=1e-9)
    # the stance feet push forward to cancel it
    assert sol.first_forces[:, 0].sum() > 30.0
    still = mpc.solve(_x0(), np.tile(_x0(), (n, 1)), FEET, np.ones((n, 4), bool))
    assert abs(still.first_forces[:, 0].sum()) < 1.0
    with pytest.raises(ValueError, match="external_force"):
        mpc.solve(_x0(), np.tile(_x0(), (n, 1)), FEET, np.ones((n, 4), bool), external_force=np.ones(2))
