"""The pose source is pluggable: registration of the camera's points gives the simulator's goal flow."""

from __future__ import annotations

import numpy as np
import pytest

from legmanip.env import EnvConfig, LegManipEnv
from legmanip.perception import GroundTruthPose, make_pose_source


def test_registered_goal_flow_matches_ground_truth_on_push_goals():
    env = LegManipEnv(EnvConfig(task="box-push-random", fidelity="proxy", pose_source="registration:icp"))
    for seed in range(2):
        obs, _ = env.reset(seed=seed)
        truth = GroundTruthPose().relative_goal_base(env.scene)
        points = obs["object_points"].astype(np.float64)
        true_flow = points @ truth[:3, :3].T + truth[:3, 3] - points
        error = np.linalg.norm(obs["goal_flow"] - true_flow, axis=1).mean()
        assert error < 0.005, f"registered goal flow is {error * 1000:.1f} mm off (seed {seed})"
        assert env.pose_source.last_result is not None
    env.close()


def test_unknown_pose_source_is_named():
    with pytest.raises(ValueError, match="telepathy"):
        make_pose_source("telepathy")
    with pytest.raises(ValueError, match="observed object points"):
        make_pose_source("registration:icp").relative_goal_base(scene=None, observed_points_base=None)
