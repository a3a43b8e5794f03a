"""Object sets and scenes."""

import json

import numpy as np
import pytest

import legsim
from legsim.objects import MULTI_MESH_IDS, multi_test_names, multi_train_names, resting_tip_margin, with_pose
from legsim.scene import convex_hull_mesh, mesh_object_from_points, polyhedron_inertia


@pytest.fixture(scope="module")
def multi():
    return legsim.object_set("multi", "train"), legsim.object_set("multi", "test")


def test_multi_set_has_fixed_27_10_split_of_5_to_10_cm_objects(multi):
    train, test = multi
    assert len(train) == 27 and len(test) == 10
    assert [o.name for o in train] == list(multi_train_names())
    assert [o.name for o in test] == list(multi_test_names())
    assert not {o.name for o in train} & {o.name for o in test}
    assert {"bottle", "pill", "dome"} <= {o.name for o in train + test}
    assert len(MULTI_MESH_IDS) == 34
    for obj in train + test:
        extent = obj.vertex_array.max(axis=0) - obj.vertex_array.min(axis=0)
        assert 0.0499 <= extent.max() <= 0.1001, obj.name
        assert 0.05 <= obj.mass <= 0.4
        com, inertia = polyhedron_inertia(obj.vertex_array, obj.face_array, obj.mass)
        np.testing.assert_allclose(com, 0.0, atol=1e-9)  # hulls are centred on their centre of mass
        assert np.all(np.linalg.eigvalsh(inertia) > 0)


def test_unknown_set_and_split_raise():
    with pytest.raises(ValueError, match="unknown object set"):
        legsim.object_set("kitchen")
    with pytest.raises(ValueError, match="unknown split"):
        legsim.object_set("multi", "val")


def test_polyhedron_inertia_of_a_box_is_exact():
    pts = np.array([[x, y, z] for x in (-0.05, 0.05) for y in (-0.02, 0.02) for z in (-0.03, 0.03)])
    verts, faces = convex_hull_mesh(pts)
    com, inertia = polyhedron_inertia(verts, faces, 1.2)
    expected = 1.2 / 12 * np.array([0.04**2 + 0.06**2, 0.1**2 + 0.06**2, 0.1**2 + 0.04**2])
    np.testing.assert_allclose(np.diag(inertia), expected, rtol=1e-9)
    np.testing.assert_allclose(com, 0.0, atol=1e-12)


def test_obj_directory_loads_as_object_set(tmp_path):
    cube = "\n".join(f"v {x} {y} {z}" for x in (0, 0.06) for y in (0, 0.05) for z in (0, 0.04))
    (tmp_path / "cube.obj").write_text(cube + "\nf 1 2 3\n")
    (tmp_path / "wedge.obj").write_text("v 0 0 0\nv 0.07 0 0\nv 0 0.07 0\nv 0 0 0.05\nv 0.07 0 0.05\nv 0 0.07 0.05\n")
    objects = legsim.load_object_dir(tmp_path)
    assert [o.name for o in objects] == ["cube", "wedge"]
    extent = objects[0].vertex_array.max(axis=0) - objects[0].vertex_array.min(axis=0)
    np.testing.assert_allclose(extent, [0.06, 0.05, 0.04], atol=1e-12)
    assert legsim.object_set(str(tmp_path)) == objects
    with pytest.raises(ValueError, match="no .obj"):
        legsim.load_object_dir(tmp_path / "..")
    with pytest.raises(FileNotFoundError):
        legsim.load_object_dir(tmp_path / "missing")


@pytest.mark.parametrize("backend", ["mujoco", "pybullet"])
def test_set_objects_rest_where_placed_in_both_backends(multi, backend):
    train, test = multi
    chosen = (train[0], train[5], test[3])
    objects = tuple(with_pose(o, (0.45, -0.15 + 0.15 * i, o.half_height() + 0.001)) for i, o in enumerate(chosen))
    sim = legsim.make(backend, legsim.SceneConfig(name="three", objects=objects))
    sim.hold_base()
    for _ in range(500):
        sim.step(np.zeros(12))
    for obj in objects:
        pos = sim.object_pose(obj.name)[:3, 3]
        np.testing.assert_allclose(pos[:2], obj.position[:2], atol=2e-3)
        assert pos[2] == pytest.approx(obj.half_height(), abs=1.5e-3)
    frame = sim.capture()
    for obj in objects:
        assert len(frame.points_of(obj.name)) > 100, obj.name
    sim.close()


def test_scene_rejects_duplicate_and_reserved_names():
    box = legsim.BoxObject(name="a")
    with pytest.raises(ValueError, match="unique"):
        legsim.SceneConfig(objects=(box, box))
    with pytest.raises(ValueError, match="reserved"):
        legsim.SceneConfig(objects=(legsim.BoxObject(name="ground"),))
    with pytest.raises(TypeError, match="SceneConfig"):
        legsim.make("mujoco", 42)


@pytest.mark.parametrize("backend", ["mujoco", "pybullet"])
def test_all_37_objects_rest_upright_where_placed(multi, backend):
    objects = multi[0] + multi[1]
    placed = tuple(with_pose(o, (0.6 + 0.15 * (i % 6), -0.45 + 0.15 * (i // 6), o.half_height() + 0.001))
                   for i, o in enumerate(objects))
    sim = legsim.make(backend, legsim.SceneConfig(name="all", objects=placed))
    sim.hold_base()
    for _ in range(800):
        sim.step(np.zeros(12))
    for obj in placed:
        T = sim.object_pose(obj.name)
        assert np.linalg.norm(T[:2, 3] - np.asarray(obj.position[:2])) < 3e-3, obj.name
        assert T[2, 2] > np.cos(np.radians(3.0)), obj.name  # did not tip over
    sim.close()


def _prism(section_yz, length_x):
    """Points of the prism that extrudes the (y, z) polygon ``section_yz`` along x over ``length_x``."""
    return np.array([(sx * length_x / 2, y, z) for sx in (-1.0, 1.0) for y, z in section_yz])


def test_resting_tip_margin_of_a_box_is_half_its_narrower_side():
    box = mesh_object_from_points(_prism([(0, 0), (0.06, 0), (0.06, 0.05), (0, 0.05)], 0.08), name="box")
    assert resting_tip_margin(box) == pytest.approx(0.03, abs=1e-9)


def test_a_leaning_prism_rolls_onto_its_side_and_rests_with_that_sides_margin():
    # Trapezoid section: a 2 cm base under a body that leans to +y, so its centre of mass projects off the
    # base and it rolls over the base's +y edge onto the slanted side from (0.02, 0) to (0.10, 0.05).
    section = np.array([(0.0, 0.0), (0.02, 0.0), (0.10, 0.05), (0.06, 0.05)])
    obj = mesh_object_from_points(_prism(section, 0.20), name="leaning")
    # Centroid of the section by the shoelace formula, in the frame of the points given.
    y, z = section[:, 0], section[:, 1]
    cross = y * np.roll(z, -1) - np.roll(y, -1) * z
    area = cross.sum() / 2
    centroid = np.array([((y + np.roll(y, -1)) * cross).sum(), ((z + np.roll(z, -1)) * cross).sum()]) / (6 * area)
    assert not 0.0 <= centroid[0] <= 0.02  # off the base: it must roll
    side = section[2] - section[1]
    along = float((centroid - section[1]) @ side / np.linalg.norm(side))
    expected = min(along, np.linalg.norm(side) - along, 0.10)
    assert resting_tip_margin(obj) == pytest.approx(expected, abs=1e-9)


def test_resting_tip_margin_matches_the_contacts_mujoco_settles_on(multi):
    import mujoco
    from scipy.spatial import ConvexHull

    from legsim.backend_mujoco import scene_mjcf
    from legsim.scene import SceneConfig

    _, test = multi
    for obj in (o for o in test if o.name in ("blob062", "blob063", "blob077")):
        placed = with_pose(obj, (1.0, 0.0, obj.half_height() + 0.0005))
        model = mujoco.MjModel.from_xml_string(scene_mjcf(SceneConfig(name="settle", objects=(placed,))))
        data = mujoco.MjData(model)
        address = model.joint(f"{obj.name}_free").qposadr[0]
        data.qpos[address:address + 7] = (*placed.position, 1.0, 0.0, 0.0, 0.0)
        body, ground = model.body(obj.name).id, model.geom("ground").id
        for _ in range(500):
            mujoco.mj_step(model, data)
        contacts = np.array([c.pos[:2] for c in data.contact[:data.ncon]
                             if ground in (c.geom1, c.geom2) and body in model.geom_bodyid[[c.geom1, c.geom2]]])
        margin = float(np.min(-ConvexHull(contacts - data.xipos[body][:2]).equations[:, 2]))
        assert margin == pytest.approx(resting_tip_margin(obj), abs=1e-3), obj.name


def test_objects_command_lists_every_multi_object_with_its_resting_margin(capsys):
    from legsim.__main__ import main

    assert main(["objects", "--json"]) == 0
    rows = {row["name"]: row for row in json.loads(capsys.readouterr().out)["objects"]}
    assert len(rows) == 37 and sum(row["split"] == "test" for row in rows.values()) == 10
    assert rows["blob062"]["resting_tip_margin_cm"] == pytest.approx(0.22, abs=0.01)
    assert all(np.isfinite(row["resting_tip_margin_cm"]) and row["resting_tip_margin_cm"] > 0 for row in rows.values())
