"""Registration recovers known transforms; multi-hypothesis fixes large rotations; bad input raises."""

import numpy as np
import pytest

from ptreg import register, register_near, rotation_error_deg
from ptreg.evaluate import object_frame_errors
from ptreg.geometry import axis_angle_to_matrix, make_transform, rotation_about_point
from ptreg.shapes import HELDOUT_URDF_INDICES, random_urdf_shape
from ptreg.views import RegistrationCase, make_case, render_partial_view


@pytest.fixture(scope="module")
def shapes():
    return [random_urdf_shape(i, seed=i) for i in list(HELDOUT_URDF_INDICES)[:8]]


def case_with_rotation(shape, rng, rotation, translation=(0.03, -0.02, 0.01), noise=0.001, n_source=400):
    """A partial view vs. the full scan moved by `rotation` about the object centre plus `translation`."""
    base = make_case(shape, rng, relative="bounded", max_angle=0.0, depth_noise=noise, n_source=n_source)
    centre = base.source.mean(axis=0)
    delta = make_transform(np.eye(3), translation) @ rotation_about_point(rotation, centre)
    # base.T_target_source has zero rotation; re-pose the target by delta relative to the source's pose.
    undo = np.linalg.inv(base.T_target_source)
    target = (base.target @ undo[:3, :3].T + undo[:3, 3]) @ delta[:3, :3].T + delta[:3, 3]
    normals = base.target_normals @ (delta[:3, :3] @ undo[:3, :3]).T
    return RegistrationCase(name=base.name, source=base.source, target=target, camera_position=base.camera_position,
                            target_normals=normals, T_target_source=delta)


def succeeded(case, result, rot=5.0, trans=0.005):
    r, t = object_frame_errors(case, result.transform)
    return r < rot and t < trans


# Plain multi-rpmnet (no refinement) is not in this list: its Chamfer ranking of unrefined RPM-Net
# estimates often picks a flipped pose (about 40 % success on the benchmark); multi-rpmnet+icp is the
# usable form and is tested here.
@pytest.mark.parametrize("method", ["icp", "fpfh", "kiss", "rpmnet", "multi-rpmnet+icp", "multi-icp", "rpmnet+icp"])
def test_every_method_recovers_an_easy_transform(shapes, method):
    rng = np.random.default_rng(7)
    rotation = axis_angle_to_matrix(np.array([0.3, 0.2, 1.0]), np.radians(10))
    # FPFH needs dense, clean views (it breaks on sparse noisy ones): give it 1000 points, 0.5 mm noise.
    dense = dict(noise=0.0005, n_source=1000) if method == "fpfh" else {}
    hits = 0
    for shape in shapes[:4]:
        case = case_with_rotation(shape, rng, rotation, **dense)
        result = register(case.source, case.target, method, camera_position=case.camera_position, seed=1)
        assert result.transform.shape == (4, 4) and result.method == method and result.seconds > 0
        assert 0.0 <= result.fitness <= 1.0
        hits += succeeded(case, result, rot=10.0, trans=0.01)  # the benchmark's success criterion
    # FPFH + RANSAC is known to be fragile on sparse, noisy partial views (and its RANSAC is threaded).
    needed = 2 if method == "fpfh" else 3
    assert hits >= needed, f"{method} recovered only {hits}/4 easy transforms"


def test_point_to_plane_icp_refines_from_an_initial_guess(shapes):
    rng = np.random.default_rng(3)
    case = case_with_rotation(shapes[0], rng, axis_angle_to_matrix(np.array([0, 0, 1.0]), np.radians(30)))
    centre = case.source.mean(axis=0)
    off = make_transform(np.eye(3), [0.004, -0.003, 0.002]) @ rotation_about_point(
        axis_angle_to_matrix(np.array([1.0, 1.0, 0.0]), np.radians(6)), centre)
    init = case.T_target_source @ off
    assert not succeeded(case, type("R", (), {"transform": init})(), rot=5.0, trans=0.003)
    for normals in (case.target_normals, None):
        result = register(case.source, case.target, "icp", estimation="point_to_plane", init=init,
                          target_normals=normals, camera_position=case.camera_position)
        assert succeeded(case, result, rot=2.0, trans=0.003)


def test_multi_hypothesis_recovers_a_120_degree_yaw_that_icp_misses(shapes):
    rng = np.random.default_rng(11)
    yaw = axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), np.radians(120))
    icp_hits, multi_hits = 0, 0
    for shape in shapes[:4]:
        case = case_with_rotation(shape, rng, yaw)
        icp_hits += succeeded(case, register(case.source, case.target, "icp", camera_position=case.camera_position))
        multi = register(case.source, case.target, "multi-icp", camera_position=case.camera_position)
        assert len(multi.hypotheses) == 24 and 0 <= multi.chosen < 24
        multi_hits += succeeded(case, multi)
    assert icp_hits <= 1
    assert multi_hits >= 3


def test_random6_set_and_chamfer_weight_are_used(shapes):
    rng = np.random.default_rng(5)
    case = case_with_rotation(shapes[1], rng, np.eye(3))
    result = register(case.source, case.target, "multi-icp", rotations="random6", chamfer_weight=1.0, seed=2)
    assert len(result.hypotheses) == 6
    chosen = result.hypotheses[result.chosen]
    assert chosen.score == min(h.score for h in result.hypotheses)


def test_shipped_checkpoint_loads_and_beats_icp_on_large_rotations(shapes):
    from ptreg.rpmnet import load_model, shipped_checkpoint_info

    model = load_model()
    assert model.config.n_source > 0
    info = shipped_checkpoint_info()
    assert "command" in info and "training_minutes" in info
    rng = np.random.default_rng(21)
    icp_hits = rpm_hits = 0
    for k in range(16):  # 60-90 deg about random axes, each held-out shape twice
        axis = rng.normal(size=3)
        case = case_with_rotation(shapes[k % len(shapes)], rng, axis_angle_to_matrix(axis, np.radians(60 + 2 * k)))
        icp = register(case.source, case.target, "icp", camera_position=case.camera_position)
        rpm = register(case.source, case.target, "rpmnet", camera_position=case.camera_position)
        icp_hits += succeeded(case, icp, rot=10.0, trans=0.01)
        rpm_hits += succeeded(case, rpm, rot=10.0, trans=0.01)
    assert rpm_hits > icp_hits, f"rpmnet {rpm_hits}/16 vs icp {icp_hits}/16 on 60-90 deg rotations"


@pytest.mark.parametrize(
    "source, message",
    [
        (np.zeros((0, 3)), "empty"),
        (np.full((50, 3), np.nan), "NaN"),
        (np.random.default_rng(0).normal(size=(5, 3)), "at least 10"),
        (np.random.default_rng(0).normal(size=(50, 2)), "shape"),
        (None, "None"),
    ],
)
def test_bad_source_raises(source, message):
    target = np.random.default_rng(1).normal(size=(100, 3)) * 0.05
    with pytest.raises(ValueError, match=message):
        register(source, target, "icp")


def test_bad_options_raise():
    rng = np.random.default_rng(0)
    cloud = rng.normal(size=(100, 3)) * 0.05
    with pytest.raises(ValueError, match="unknown registration method"):
        register(cloud, cloud, "teleport")
    with pytest.raises(ValueError, match="rotation set"):
        register(cloud, cloud, "multi-icp", rotations="dodecahedron")
    with pytest.raises(TypeError, match="unknown register options"):
        register(cloud, cloud, "icp", voxel_size=3)
    with pytest.raises(ValueError, match="needs target_normals"):
        register(cloud, cloud, "icp", estimation="point_to_plane", estimate_missing_normals=False)
    with pytest.raises(ValueError, match="needs source_normals"):
        register(cloud, cloud, "rpmnet", estimate_missing_normals=False)
    with pytest.raises(ValueError, match="source_normals has 99 rows"):
        register(cloud, cloud, "rpmnet", source_normals=np.ones((99, 3)))
    with pytest.raises(ValueError, match="zero-length"):
        register(cloud, cloud, "rpmnet", target_normals=np.zeros((100, 3)))


def test_rotation_error_of_result_is_consistent(shapes):
    rng = np.random.default_rng(2)
    case = case_with_rotation(shapes[2], rng, np.eye(3), translation=(0.0, 0.0, 0.0))
    result = register(case.source, case.target, "icp", camera_position=case.camera_position)
    assert rotation_error_deg(result.transform, np.eye(4)) < 5.0


def _box_surface(size, n, rng):
    """n points uniform on the surface of a box of `size` (3,) m centred at the origin."""
    size = np.asarray(size)
    areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]]).repeat(2)
    face = rng.choice(6, size=n, p=areas / areas.sum())
    points = (rng.random((n, 3)) - 0.5) * size
    axis = face // 2
    points[np.arange(n), axis] = np.where(face % 2 == 0, -0.5, 0.5) * size[axis]
    return points


def _symmetric_box_case(seed):
    """A partial view of a box, its full scan 12 cm ahead turned 30 deg, and the box's own 180-deg turn.

    Returns (source, target, camera, truth, twin): twin = truth composed with the box's half turn about its
    vertical axis, a pose the view cannot tell from the truth. The view and the scan are independent samples.
    """
    rng = np.random.default_rng(seed)
    size = rng.uniform(0.05, 0.10, size=3)
    view = render_partial_view(_box_surface(size, 4000, rng), rng, distance=(0.4, 0.5), depth_noise=0.001)
    truth = make_transform(axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), np.radians(30.0)), [0.12, 0.02, 0.0])
    half_turn = make_transform(axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), np.pi), np.zeros(3))
    target = _box_surface(size, 1000, rng) @ truth[:3, :3].T + truth[:3, 3]
    source = view.points[rng.choice(len(view.points), size=400, replace=False)]
    return source, target, view.camera_position, truth, truth @ half_turn


@pytest.mark.parametrize("seed", [0, 1])
def test_register_near_keeps_the_branch_of_its_prior_on_a_symmetric_box(seed):
    source, target, camera, truth, twin = _symmetric_box_case(seed)
    nudge = make_transform(axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), np.radians(20.0)), [0.01, -0.01, 0.0])
    for expected in (truth, twin):
        result = register_near(source, target, expected @ nudge, "multi-icp+icp", camera_position=camera)
        assert rotation_error_deg(result.transform, expected) < 3.0
        assert np.linalg.norm(result.transform[:3, 3] - expected[:3, 3]) < 0.005
        assert [h.index for h in result.hypotheses[-2:]] == [-1, -2]  # from the prior, and its rotation centred
        assert np.isfinite(result.hypotheses[result.chosen].score)


def test_register_near_takes_the_pose_nearest_any_of_its_priors():
    source, target, camera, truth, twin = _symmetric_box_case(0)
    tipped = twin @ make_transform(axis_angle_to_matrix(np.array([1.0, 0.0, 0.0]), np.pi / 2), np.zeros(3))
    nudge = make_transform(axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), np.radians(20.0)), np.zeros(3))
    result = register_near(source, target, np.stack([tipped, truth @ nudge]), "multi-icp+icp", camera_position=camera)
    assert rotation_error_deg(result.transform, truth) < 3.0
    assert [h.index for h in result.hypotheses[-4:]] == [-1, -2, -3, -4]


@pytest.mark.parametrize("seed", [0, 1])
def test_register_near_uses_a_priors_rotation_when_its_translation_is_far_off(seed):
    """The goal as prior for an object that has turned as commanded but not yet arrived: 15 cm short."""
    rng = np.random.default_rng(seed)
    size = np.array([0.09, 0.07, 0.05])
    view = render_partial_view(_box_surface(size, 4000, rng), rng, distance=(0.4, 0.5), depth_noise=0.001)
    source = view.points[rng.choice(len(view.points), size=400, replace=False)]
    flipped = axis_angle_to_matrix(np.array([1.0, 0.0, 0.0]), np.pi / 2) @ axis_angle_to_matrix(
        np.array([0.0, 0.0, 1.0]), np.radians(20.0))
    truth = make_transform(flipped, [0.15, 0.02, 0.0])
    target = _box_surface(size, 1000, rng) @ truth[:3, :3].T + truth[:3, 3]
    short = truth.copy()
    short[:3, 3] += [-0.15, 0.04, 0.0]
    result = register_near(source, target, short, "icp", camera_position=view.camera_position)
    assert rotation_error_deg(result.transform, truth) < 3.0
    assert np.linalg.norm(result.transform[:3, 3] - truth[:3, 3]) < 0.005
    assert result.hypotheses[result.chosen].index == -2  # the start at the prior's rotation, centred
    # Recentring only the second of two priors adds only its candidate
    both = register_near(source, target, np.stack([short, short]), "icp", recentre=[False, True],
                         camera_position=view.camera_position)
    assert [h.index for h in both.hypotheses[-3:]] == [-1, -2, -4]
    assert rotation_error_deg(both.transform, truth) < 3.0


def test_register_near_recentres_on_the_visible_part_of_the_scan():
    """A camera frame of legmanip's box-flip-push (MuJoCo, full fidelity, seed 0, episode 6) right after the flip: the
    box has turned as its goal asked (6 degrees off) but stands 6 cm short of it. The view's centroid sits 5 cm from
    the whole scan's, beyond ICP's reach; centred on the scan's camera-visible part, ICP finds the box."""
    from pathlib import Path

    from ptreg.metrics import mean_flow_error

    frame = np.load(Path(__file__).parent / "data" / "flipped_box_view.npz")
    source, target = frame["source"].astype(np.float64), frame["target"].astype(np.float64)
    result = register_near(source, target, np.eye(4), "icp", camera_position=frame["camera"])
    centred = next(h for h in result.hypotheses if h.index == -2)
    assert mean_flow_error(source, centred.transform, frame["truth"]) < 0.01
    assert mean_flow_error(source, result.transform, frame["truth"]) < 0.01


@pytest.mark.parametrize("seed", [0, 1])
def test_register_near_start_rotations_reach_a_big_turn_measured_from_the_prior(seed):
    """A box turned 70 degrees since its prior: ICP from the prior settles 64-96 degrees off (seeds 0-3); a start
    rotation 10 degrees short of the turn finds it, and its turn is still measured from the prior."""
    rng = np.random.default_rng(seed)
    size = np.array([0.09, 0.06, 0.05])
    view = render_partial_view(_box_surface(size, 4000, rng), rng, distance=(0.4, 0.5), depth_noise=0.001)
    source = view.points[rng.choice(len(view.points), size=400, replace=False)]
    up = np.array([0.0, 0.0, 1.0])
    truth = make_transform(axis_angle_to_matrix(up, np.radians(70.0)), [0.15, 0.02, 0.0])
    target = _box_surface(size, 1000, rng) @ truth[:3, :3].T + truth[:3, 3]
    prior = make_transform(np.eye(3), truth[:3, 3])
    result = register_near(source, target, prior, "icp", start_rotations=[axis_angle_to_matrix(up, np.radians(60.0))],
                           camera_position=view.camera_position)
    assert rotation_error_deg(result.transform, truth) < 3.0
    assert np.linalg.norm(result.transform[:3, 3] - truth[:3, 3]) < 0.005
    chosen = result.hypotheses[result.chosen]
    assert chosen.index == -3 and chosen.score == pytest.approx(70.0, abs=3.0)  # K = 1: -1 - 2K - m


def test_register_near_penalised_prior_gives_way_to_the_other():
    """The truth and its twin, each near one prior: the pick follows whichever prior is not penalised."""
    source, target, camera, truth, twin = _symmetric_box_case(1)
    nudge = make_transform(axis_angle_to_matrix(np.array([0.0, 0.0, 1.0]), np.radians(10.0)), np.zeros(3))
    priors = np.stack([truth @ nudge, twin @ nudge])
    for penalty, expected in (([60.0, 0.0], twin), ([0.0, 60.0], truth)):
        result = register_near(source, target, priors, "multi-icp+icp", prior_penalty_deg=penalty,
                               camera_position=camera)
        assert rotation_error_deg(result.transform, expected) < 3.0, penalty
        assert result.hypotheses[result.chosen].score < 20.0


def test_register_near_refuses_bad_priors_and_tolerances():
    source, target, camera, truth, _ = _symmetric_box_case(0)
    with pytest.raises(ValueError, match="prior 0 must have shape"):
        register_near(source, target, np.eye(3))
    with pytest.raises(ValueError, match="prior 1 contains NaN"):
        register_near(source, target, np.stack([truth, np.full((4, 4), np.nan)]))
    with pytest.raises(ValueError, match="priors must have shape"):
        register_near(source, target, np.zeros((0, 4, 4)))
    with pytest.raises(ValueError, match="fit_tolerance"):
        register_near(source, target, truth, fit_tolerance=-0.1)
    with pytest.raises(ValueError, match="prior_penalty_deg must be 2"):
        register_near(source, target, np.stack([truth, truth]), prior_penalty_deg=[1.0])
    with pytest.raises(ValueError, match="prior_penalty_deg"):
        register_near(source, target, truth, prior_penalty_deg=[-5.0])
    with pytest.raises(ValueError, match="recentre must be"):
        register_near(source, target, np.stack([truth, truth]), recentre=[True])
    with pytest.raises(ValueError, match="start_rotations must have shape"):
        register_near(source, target, truth, start_rotations=np.eye(3))
    with pytest.raises(ValueError, match="start rotation 0 contains NaN"):
        register_near(source, target, truth, start_rotations=np.full((1, 3, 3), np.nan))
