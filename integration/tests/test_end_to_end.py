"""Short end-to-end runs: one primitive of every task, in both fidelities and both simulators."""

from __future__ import annotations

import json

import numpy as np
import pytest

import pcpolicy
from legmanip.env import ENV_IDS, EnvConfig, LegManipEnv, register_envs
from legmanip.tasks import TASK_NAMES


@pytest.mark.parametrize("sim", ["mujoco", "pybullet"])
@pytest.mark.parametrize("fidelity", ["proxy", "full"])
@pytest.mark.parametrize("task", TASK_NAMES)
def test_one_planning_primitive_per_task(task, fidelity, sim):
    config = EnvConfig(task=task, sim=sim, fidelity=fidelity, task_overrides=(("max_steps", 1),))
    env = LegManipEnv(config)
    obs, info = env.reset(seed=11)
    assert env.observation_space.contains(obs)
    start_flow = info["mean_flow_m"]
    assert 0.05 < start_flow < 0.3
    policy = pcpolicy.PlanningPolicy(legs=config.legs, motion_scale=config.executor_config().motion_scale_m)
    action = policy.act(pcpolicy.Observation.from_dict(obs))
    obs, reward, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, config.legs))
    assert np.isfinite(reward) and reward <= 0
    assert terminated or truncated  # one step allowed
    assert not info["fell"], info
    assert info["steps"] == 1
    json.dumps(info)  # infos are plain data
    state = env.sim.state()
    assert state.base_pos[2] > 0.15  # the robot is still up
    env.close()


def test_registered_env_ids_make_environments():
    import gymnasium as gym

    register_envs()
    assert set(ENV_IDS) == set(TASK_NAMES)
    env = gym.make("legmanip/BoxPushFixed-v0", fidelity="proxy")
    obs, _ = env.reset(seed=0)
    assert obs["object_points"].shape == (400, 3)
    env.close()


def test_full_fidelity_start_phase_flips_with_the_tasks_clearance_and_pushes_with_the_callers():
    """At full fidelity one controller serves the whole episode: the planner's flip in the start phase runs with
    box-flip-push's 3.5 cm approach clearance and the paper's 450 N/m foot, the caller's next push with its own
    straight approach and 600 N/m, and the box comes up goal face up with the robot standing."""
    from legmanip.tasks import episodes

    env = LegManipEnv(EnvConfig(task="box-flip-push", fidelity="full", legs=("FL", "FR"), start_phase="planning-flip",
                                executor_overrides=(("approach_clearance_m", 0.0), ("manipulation_kp_n_per_m", 600.0))))
    obs, info = env.reset(seed=0, options={"episode": episodes(env.task, 1, 0)[0]})
    controller = env.scene.executor_state["controller"]
    assert info["start_phase_ok"] and info["steps"] == 1 and info["start_falls"] == 0
    assert controller.config.approach_clearance == pytest.approx(0.035)
    assert controller.config.gains.kp == (450.0, 450.0, 450.0)
    action = pcpolicy.PlanningPolicy(legs=env.config.legs, motion_scale=env.executor_config.motion_scale_m).act(
        pcpolicy.Observation.from_dict(obs))
    _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, env.config.legs))
    assert env.scene.executor_state["controller"].config.approach_clearance == 0.0
    assert env.scene.executor_state["controller"].config.gains.kp == (600.0, 600.0, 600.0)
    assert not info["fell"] and info["steps"] == 2 and env.sim.state().base_pos[2] > 0.15
    env.close()


def test_a_stiffer_manipulating_foot_pushes_a_box_that_the_papers_gain_cannot_slide():
    """Full fidelity, the flip task's ground friction (1.0), a 5 cm level push high on the box's back face: the
    paper's 450 N/m foot moves the box about 1 cm (session 32's probe: about 1 cm for any push of 3-8 cm);
    at 900 N/m it moves it about as commanded."""
    moved = {}
    for kp in (450.0, 900.0):
        env = LegManipEnv(EnvConfig(task="box-push-fixed", fidelity="full",
                                    task_overrides=(("object_friction", 1.0),),
                                    executor_overrides=(("contact_standoff_m", 0.023),
                                                        ("manipulation_kp_n_per_m", kp))))
        assert env.executor.controller_config.gains.kp == (kp, kp, kp)
        obs, _ = env.reset(seed=0)
        points = pcpolicy.Observation.from_dict(obs).object_points
        back = np.flatnonzero(points[:, 0] < points[:, 0].min() + 0.005)
        middle = np.abs(points[back, 1] - np.median(points[:, 1])) + np.abs(points[back, 2] - np.median(points[:, 2]))
        action = pcpolicy.Action(leg="FL", point_index=int(back[np.argmin(middle)]),
                                 motion=np.array([0.05 / env.executor_config.motion_scale_m, 0.0, 0.0]))
        start = env.scene.object_pose()[:3, 3].copy()
        _, _, _, _, info = env.step(pcpolicy.spaces.encode_action(action, ("FL",)))
        assert not info["unreachable"] and not info["fell"]
        moved[kp] = float(env.scene.object_pose()[0, 3] - start[0])
        env.close()
    assert moved[450.0] < 0.02, moved
    assert 0.04 < moved[900.0] < 0.06, moved
