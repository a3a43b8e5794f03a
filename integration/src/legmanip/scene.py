"""An episode's simulator scene: legsim objects from a drawn episode, the settled start, the goal pose."""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

import legsim
from legmanip.flow import box_surface_points
from legmanip.geometry import make_transform, matrix_to_quat, quat_to_matrix, rotation_about_axis
from legmanip.tasks import Episode, TaskConfig, flip_rest_height

OBJECT_NAME = "object"
DROP_CLEARANCE_M = 0.002  # objects start this far above the ground and settle


@dataclass(kw_only=True, eq=False)
class EpisodeScene:
    """A live episode: the simulator, the object, its goal and the executor's per-episode state."""

    sim: object  # legsim.Simulator
    episode: Episode
    object_name: str
    model_points: np.ndarray  # (N, 3) full-scan points in the object frame, m
    goal_pose: np.ndarray  # (4, 4) T_world_goal
    start_pose: np.ndarray  # (4, 4) T_world_object after settling
    executor_state: dict = field(default_factory=dict)

    def base_pose(self) -> np.ndarray:
        """Returns T_world_base (4x4) of the robot now."""
        state = self.sim.state()
        return make_transform(quat_to_matrix(state.base_quat), state.base_pos)

    def object_pose(self) -> np.ndarray:
        """Returns T_world_object (4x4) now."""
        return self.sim.object_pose(self.object_name)

    def close(self) -> None:
        """Releases the simulator."""
        self.sim.close()


@functools.lru_cache(maxsize=8)
def _object_set(split: str, objects_dir: str | None):
    return legsim.object_set(objects_dir or "multi", split=split)


def object_set_names(task: TaskConfig) -> tuple[str, ...]:
    """Returns the names of the mesh objects a multi-object task draws from."""
    return tuple(obj.name for obj in _object_set(task.object_split, task.objects_dir))


def scene_object(episode: Episode, task: TaskConfig):
    """Returns the legsim object of an episode, placed at its start pose (world)."""
    x, y, yaw = episode.object_start_xy_yaw
    quat = tuple(matrix_to_quat(rotation_about_axis("z", yaw)))
    choice = episode.obj
    if choice.kind == "box":
        z = choice.size[2] / 2 + DROP_CLEARANCE_M
        return legsim.BoxObject(name=OBJECT_NAME, size=choice.size, mass=choice.mass_kg, friction=choice.friction,
                                position=(x, y, z), quat=quat)
    meshes = {obj.name: obj for obj in _object_set(task.object_split, task.objects_dir)}
    if choice.name not in meshes:
        raise ValueError(f"unknown object {choice.name!r} in the {task.object_split!r} object set")
    mesh = meshes[choice.name]
    vertices = mesh.vertices
    if choice.height_scale != 1.0:  # ObjectChoice has checked it is positive
        # a positive scale along one axis keeps the hull convex and its faces' winding
        vertices = tuple(map(tuple, mesh.vertex_array * np.array([1.0, 1.0, choice.height_scale])))
    z = float(-np.min(np.asarray(vertices)[:, 2])) + DROP_CLEARANCE_M
    return legsim.MeshObject(name=OBJECT_NAME, vertices=vertices, faces=mesh.faces, mass=choice.mass_kg,
                             friction=choice.friction, position=(x, y, z), quat=quat, source=mesh.source)


def model_points_of(obj, n: int = 600, seed: int = 0) -> np.ndarray:
    """Returns (n, 3) points spread over an object's surface in its own frame (its full scan), m."""
    if isinstance(obj, legsim.BoxObject):
        return box_surface_points(obj.size, n=n, seed=seed)
    vertices, faces = obj.vertex_array, obj.face_array
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    areas = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    rng = np.random.default_rng(seed)
    tri = rng.choice(len(faces), size=n, p=areas / areas.sum())
    u, v = rng.random((2, n))
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    return a[tri] + u[:, None] * (b[tri] - a[tri]) + v[:, None] * (c[tri] - a[tri])


def flipped_rest_height(obj, flip_rad: float, robot_yaw: float) -> float:
    """Returns the object's centre height once flipped about the robot-frame x axis, resting on the ground."""
    if isinstance(obj, legsim.BoxObject):
        return flip_rest_height(obj.size)
    axis = rotation_about_axis("z", robot_yaw) @ np.array([1.0, 0.0, 0.0])
    rotated = obj.vertex_array @ (rotation_about_axis(axis, flip_rad)).T
    return float(-rotated[:, 2].min())


def build_episode_scene(episode: Episode, task: TaskConfig, backend: str, executor, *, seed: int) -> EpisodeScene:
    """Returns the live scene of an episode: robot readied by the executor, object settled, goal set."""
    # Build the simulator
    obj = scene_object(episode, task)
    base_height = executor.nominal_base_height()
    robot_pose = episode.robot_pose(base_height)
    scene_config = legsim.SceneConfig(
        objects=(obj,),
        robot_base_position=tuple(robot_pose[:3, 3]),
        robot_base_quat=tuple(matrix_to_quat(robot_pose[:3, :3])),
    )
    sim = legsim.make(backend, scene_config, dt=executor.sim_dt, seed=seed)
    scene = EpisodeScene(sim=sim, episode=episode, object_name=OBJECT_NAME,
                         model_points=model_points_of(obj, seed=seed), goal_pose=np.eye(4), start_pose=np.eye(4))

    # Ready the robot and let the object come to rest
    executor.prepare(scene)
    start = scene.object_pose()
    scene.start_pose = start
    rest = flipped_rest_height(obj, episode.flip_rad, episode.robot_base_xy_yaw[2]) if episode.flip_rad else None
    scene.goal_pose = episode.goal_pose(start, rest_height_after_flip=rest)
    return scene
