"""Unitree Go1 in MuJoCo and PyBullet behind one Simulator protocol."""

__version__ = "0.1.0"

__all__ = ["__version__"]
