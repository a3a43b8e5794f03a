"""Loco-manipulation controller: kinematics, convex MPC, impedance control, gait, FSM, state estimation."""

__version__ = "0.1.0"

from .model import (  # noqa: E402
    LEG_NAMES,
    COMShiftPose,
    IKResult,
    LegKinematics,
    RobotModel,
    UnreachableError,
    default_foot_frames,
    default_joint_names,
)
from .mpc import (  # noqa: E402
    ConvexMPC,
    MPCConfig,
    MPCError,
    MPCSolution,
    StandQPConfig,
    StandQPSolution,
    solve_stand_qp,
)
from .state import RobotState  # noqa: E402

__all__ = [
    "__version__",
    "LEG_NAMES",
    "COMShiftPose",
    "ConvexMPC",
    "IKResult",
    "LegKinematics",
    "MPCConfig",
    "MPCError",
    "MPCSolution",
    "RobotModel",
    "RobotState",
    "StandQPConfig",
    "StandQPSolution",
    "UnreachableError",
    "default_foot_frames",
    "default_joint_names",
    "solve_stand_qp",
]
