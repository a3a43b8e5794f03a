"""Unitree Go1 in MuJoCo and PyBullet behind one Simulator protocol."""

__version__ = "0.1.0"

from .generate import mjcf_path, urdf_path
from .robot import FOOT_NAMES, GO1, JOINT_NAMES, LEG_NAMES, RobotDescription

__all__ = [
    "__version__",
    "FOOT_NAMES",
    "GO1",
    "JOINT_NAMES",
    "LEG_NAMES",
    "RobotDescription",
    "mjcf_path",
    "urdf_path",
]
