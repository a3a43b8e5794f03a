"""legctl's reach crouch on the whole robot: a contact beyond the level three-leg stance's reach is pushed from a
lowered trunk, and the robot stays up and stands back up (MuJoCo, full fidelity)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import legctl
import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.executor import to_controller_state

# The box's centre 48 cm ahead: its back face 43-46 cm ahead, past the front-left foot's reach at its low edge
# from the level COM-shifted stance.
FAR_BOX = (("object_xy", (0.48, 0.12)), ("max_steps", 1))


@pytest.mark.parametrize("fidelity", ["proxy", "full"])
def test_a_crouch_pushes_a_box_beyond_the_level_stances_reach(fidelity):
    env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity=fidelity, task_overrides=FAR_BOX,
                                executor_overrides=(("reach_crouch_m", 0.05),)))
    env.reset(seed=3)
    points = env.observation.object_points
    # Low points on the back face, pushed straight ahead
    low_back = np.flatnonzero((points[:, 0] < points[:, 0].min() + 0.01)
                              & (points[:, 2] < points[:, 2].min() + 0.015))
    assert len(low_back) > 0
    forward = np.tile([0.3, 0.0, 0.0], (len(low_back), 1))
    crouching = env.reachable_actions("FL", low_back, forward)
    level_config = dataclasses.replace(env.executor.controller_config, reach_crouch=0.0)
    level = legctl.reachable_contacts(env.executor.model, level_config, to_controller_state(env.sim.state()), "FL",
                                      points[low_back].astype(np.float64),
                                      forward * env.executor_config.motion_scale_m)
    beyond = np.flatnonzero(crouching & ~level)
    assert len(beyond) > 0, "no low back point needs the crouch: the test box is not far enough"

    # Push at one of them
    start_height = env.sim.state().base_pos[2]
    start_x = env.scene.object_pose()[0, 3]
    action = pcpolicy.Action(leg="FL", point_index=int(low_back[beyond[0]]), motion=np.array([0.3, 0.0, 0.0]))
    _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL",)))
    assert not info["unreachable"] and not info["fell"], info["primitive"]
    assert info["primitive"]["contact_error_m"] < 0.03  # the foot (2 cm radius) meets the box's face
    assert env.scene.object_pose()[0, 3] - start_x > 0.01, "the box did not move forward"
    # standing again at the stand height, not crouched
    assert env.sim.state().base_pos[2] == pytest.approx(start_height, abs=0.01)
    if fidelity == "full":
        assert env.scene.executor_state["controller"].crouch > 0.0
    env.close()
