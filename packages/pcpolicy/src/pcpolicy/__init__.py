"""Hybrid actor-critic maps on point clouds (PointNet++, HACMan-style TD3 on Stable-Baselines3, leg selection).

Public API:
    Observation, Action                       -- dataclasses (robot base frame, float32, metres)
    spaces.observation_space / action_space   -- gymnasium spaces; spaces.encode_action / decode_action
    HybridTD3                                 -- Stable-Baselines3 TD3 subclass (location policy over critic maps)
    Policy                                    -- learned policy: act(obs) -> Action, critic_map(obs), from_checkpoint
    RandomLocationPolicy, FlowPolicy, PlanningPolicy -- the paper's baselines
    HybridTD3Config, default_config, paper_network_config, cpu_network_config
    MapConstraint, chain_map_constraints      -- the map-constraint hook's type, and several constraints as one
    testing                                   -- PushBoxEnv, a small fast env speaking these spaces
"""

__version__ = "0.1.13"

from . import spaces  # noqa: E402
from .config import (  # noqa: E402
    HybridTD3Config,
    NetworkConfig,
    cpu_network_config,
    default_config,
    network_config,
    paper_network_config,
)
from .maps import ChainedMapConstraint, MapConstraint, chain_map_constraints  # noqa: E402
from .policy import (  # noqa: E402
    FlowPolicy,
    PlanningPolicy,
    PointCloudPolicy,
    Policy,
    RandomLocationPolicy,
    goal_tilt_deg,
    goal_tilt_deg_batch,
    greedy_action,
    shipped_checkpoint,
)
from .spaces import Action, Observation, action_space, decode_action, encode_action, observation_space  # noqa: E402
from .td3 import (  # noqa: E402
    EpisodeTransition,
    GoalRelabeller,
    HybridReplayBuffer,
    HybridTD3,
    PointCloudTD3Policy,
    RefusedAction,
    RelabelledTransition,
)

__all__ = [
    "__version__",
    "goal_tilt_deg",
    "goal_tilt_deg_batch",
    "greedy_action",
    "ChainedMapConstraint",
    "MapConstraint",
    "chain_map_constraints",
    "spaces",
    "Observation",
    "Action",
    "observation_space",
    "action_space",
    "encode_action",
    "decode_action",
    "EpisodeTransition",
    "GoalRelabeller",
    "HybridTD3",
    "RefusedAction",
    "RelabelledTransition",
    "HybridTD3Config",
    "HybridReplayBuffer",
    "PointCloudTD3Policy",
    "NetworkConfig",
    "default_config",
    "network_config",
    "paper_network_config",
    "cpu_network_config",
    "Policy",
    "PointCloudPolicy",
    "RandomLocationPolicy",
    "FlowPolicy",
    "PlanningPolicy",
    "shipped_checkpoint",
]
