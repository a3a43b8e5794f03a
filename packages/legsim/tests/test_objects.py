"""Object sets and scenes."""

import numpy as np
import pytest

import legsim
from legsim.objects import MULTI_MESH_IDS, multi_test_names, multi_train_names, with_pose
from legsim.scene import convex_hull_mesh, polyhedron_inertia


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
