"""Hybrid actor-critic maps on point clouds (PointNet++, HACMan-style TD3 on Stable-Baselines3)."""

__version__ = "0.1.0"

__all__ = ["__version__"]
