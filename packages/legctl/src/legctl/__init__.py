"""Loco-manipulation controller: kinematics, convex MPC, impedance control, gait, FSM, state estimation."""

__version__ = "0.1.11"

from . import state  # noqa: E402,F401
from .controller import (  # noqa: E402
    FSM_STATES,
    ControllerConfig,
    ControllerEvent,
    LegImpedanceExecutor,
    LocoManipController,
    approach_push_segments,
    clearing_path,
    crouch_levels,
    default_config,
    manipulation_pose,
    reachable_contacts,
    reachable_points_by_crouch,
)
from .estimation import GroundTruthEstimator, KalmanConfig, KalmanEstimator  # noqa: E402
from .gait import GaitConfig, GaitSchedule, bezier_swing, raibert_foothold  # noqa: E402
from .impedance import ImpedanceGains, impedance_torques  # noqa: E402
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
    "ControllerConfig",
    "ControllerEvent",
    "FSM_STATES",
    "GaitConfig",
    "GaitSchedule",
    "GroundTruthEstimator",
    "ImpedanceGains",
    "KalmanConfig",
    "KalmanEstimator",
    "LegImpedanceExecutor",
    "LocoManipController",
    "bezier_swing",
    "default_config",
    "impedance_torques",
    "raibert_foothold",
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
    "approach_push_segments",
    "clearing_path",
    "reachable_contacts",
    "reachable_points_by_crouch",
    "manipulation_pose",
    "crouch_levels",
    "default_foot_frames",
    "default_joint_names",
    "solve_stand_qp",
]
