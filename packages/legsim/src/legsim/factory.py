"""``legsim.make``: one entry point for both backends."""

from __future__ import annotations

from .camera import HEAD_CAMERA, CameraConfig
from .robot import GO1, RobotDescription
from .scene import SceneConfig, named_scene
from .sim import SimulatorBase

BACKENDS: tuple[str, ...] = ("mujoco", "pybullet")
"""Backend names ``make`` accepts."""


def make(backend: str, scene: SceneConfig | str = "flat", *, dt: float = 0.001, seed: int = 0,
         robot: RobotDescription = GO1, cameras: tuple[CameraConfig, ...] = (HEAD_CAMERA,)) -> SimulatorBase:
    """A simulator of ``robot`` in ``scene`` (a SceneConfig or a scene name), stepping ``dt`` s."""
    if isinstance(scene, str):
        scene = named_scene(scene)
    elif not isinstance(scene, SceneConfig):
        raise TypeError(f"scene must be a SceneConfig or a scene name, got {type(scene).__name__}")
    if backend == "mujoco":
        from .backend_mujoco import MujocoSimulator

        return MujocoSimulator(scene, dt=dt, seed=seed, robot=robot, cameras=cameras)
    if backend == "pybullet":
        from .backend_pybullet import PybulletSimulator

        return PybulletSimulator(scene, dt=dt, seed=seed, robot=robot, cameras=cameras)
    raise ValueError(f"unknown backend {backend!r}; choose one of {list(BACKENDS)}")
