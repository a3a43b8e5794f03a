"""Unitree Go1 in MuJoCo and PyBullet behind one Simulator protocol.

One robot description (:data:`GO1`) generates both the URDF and the MJCF; :func:`make` builds a
simulator of either backend for a :class:`SceneConfig`; ``capture`` gives depth, segmentation and a
labelled point cloud in the robot's base frame.
"""

__version__ = "0.1.3"

import os as _os

# Headless rendering by default: MuJoCo picks its GL platform when it is first imported.
_os.environ.setdefault("MUJOCO_GL", "egl")

from .camera import HEAD_CAMERA, CameraConfig, CameraFrame, DepthNoise
from .factory import BACKENDS, make
from .generate import mjcf_path, urdf_path
from .objects import ObjectSet, load_object_dir, object_set, resting_tip_margin
from .robot import FOOT_NAMES, GO1, JOINT_NAMES, LEG_NAMES, RobotDescription
from .scene import BoxObject, MeshObject, SceneConfig, box_scene, mesh_object_from_obj, named_scene
from .sim import RobotState, Simulator, pose_matrix

__all__ = [
    "__version__",
    "BACKENDS",
    "FOOT_NAMES",
    "GO1",
    "HEAD_CAMERA",
    "JOINT_NAMES",
    "LEG_NAMES",
    "BoxObject",
    "CameraConfig",
    "CameraFrame",
    "DepthNoise",
    "MeshObject",
    "ObjectSet",
    "RobotDescription",
    "RobotState",
    "SceneConfig",
    "Simulator",
    "box_scene",
    "load_object_dir",
    "make",
    "mesh_object_from_obj",
    "mjcf_path",
    "named_scene",
    "object_set",
    "pose_matrix",
    "resting_tip_margin",
    "urdf_path",
]
