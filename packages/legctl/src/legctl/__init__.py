"""Loco-manipulation controller: kinematics, convex MPC, impedance control, gait, FSM, state estimation."""

__version__ = "0.1.0"

__all__ = ["__version__"]
