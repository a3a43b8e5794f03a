"""Gymnasium environments for the five tasks, speaking pcpolicy's observation and action spaces.

One step of the environment is one manipulation primitive (pre-contact, contact, push) executed by the
chosen fidelity's executor, then the object settles and the camera looks again. Seven steps an episode;
success is a mean flow under 3 cm (paper).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import gymnasium as gym
import numpy as np

import legsim
import pcpolicy
from legmanip.executor import ExecutorConfig, PrimitiveResult, make_executor
from legmanip.flow import mean_flow
from legmanip.perception import (
    PerceptionConfig,
    PerceptionError,
    make_pose_source,
    observation_flow,
    split_clouds,
)
from legmanip.scene import EpisodeScene, build_episode_scene
from legmanip.tasks import TaskConfig, sample_episode, task_config
from pcpolicy import spaces as pc_spaces


@dataclass(frozen=True, kw_only=True)
class EnvConfig:
    """Everything that defines an environment instance."""

    task: str = "box-push-random"
    sim: str = "mujoco"
    fidelity: str = "proxy"  # "proxy" (trunk held) or "full" (whole robot under MPC)
    legs: tuple[str, ...] = ("FL",)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    executor: ExecutorConfig = field(default_factory=ExecutorConfig)
    camera_noise: bool = True
    unreachable_penalty: float = 0.05  # subtracted from the reward when the contact is out of reach
    fall_penalty: float = 1.0
    task_overrides: tuple[tuple[str, object], ...] = ()
    # ExecutorConfig fields (name, value) applied after the task's own executor_overrides, so that a caller can
    # change a setting a task fixes (e.g. ("approach_clearance_m", 0.0) for the straight approach on box-flip-push).
    executor_overrides: tuple[tuple[str, object], ...] = ()
    pose_source: str = "ground_truth"  # or "registration[:<ptreg method>]": goal flow from the camera alone

    def task_config(self) -> TaskConfig:
        """Returns the task configuration with this env's overrides applied."""
        return task_config(self.task, **dict(self.task_overrides))

    def executor_config(self) -> ExecutorConfig:
        """Returns the executor configuration the env runs: `executor`, then the task's overrides, then this
        env's `executor_overrides`."""
        return executor_config_for(self.executor, self.task_config(), self.executor_overrides)


def executor_config_for(config: ExecutorConfig, task: TaskConfig,
                        overrides: tuple[tuple[str, object], ...] = ()) -> ExecutorConfig:
    """Returns `config` with the task's executor overrides applied, then `overrides` (the caller's, which win)."""
    known = {f.name for f in dataclasses.fields(ExecutorConfig)}
    for source, settings in ((f"task {task.name!r}", task.executor_overrides), ("executor_overrides", overrides)):
        unknown = sorted(set(dict(settings)) - known)
        if unknown:
            raise ValueError(f"{source} overrides unknown executor settings {unknown}; known: {sorted(known)}")
        bad = sorted(name for name, value in settings if not (isinstance(value, (int, float))
                                                             and not isinstance(value, bool) and np.isfinite(value)))
        if bad:  # every ExecutorConfig field is a number
            raise ValueError(f"{source} sets executor settings {bad} to values that are not finite numbers")
        config = dataclasses.replace(config, **dict(settings))
    return config


def parse_executor_overrides(items: list[str] | None) -> tuple[tuple[str, object], ...]:
    """Returns ((name, value), ...) from command-line items 'NAME=VALUE', each value converted to the type of
    that ExecutorConfig field; ValueError naming the item for an unknown field or a bad value."""
    types = {f.name: type(getattr(ExecutorConfig(), f.name)) for f in dataclasses.fields(ExecutorConfig)}
    parsed = []
    for item in items or ():
        name, sep, text = item.partition("=")
        if not sep or name not in types:
            raise ValueError(f"executor override {item!r} must be NAME=VALUE with NAME one of {sorted(types)}")
        try:
            value = types[name](text)
        except ValueError as error:
            raise ValueError(f"executor override {item!r}: {error}") from None
        if isinstance(value, float) and not np.isfinite(value):
            raise ValueError(f"executor override {item!r} must be finite")
        parsed.append((name, value))
    return tuple(parsed)


class LegManipEnv(gym.Env):
    """One Go1 in front of one object; each step is one push or flip primitive with a front leg."""

    metadata = {"render_modes": ["rgb_array"]}

    def __init__(self, config: EnvConfig | None = None, *, pose_source=None, render_mode: str | None = None,
                 **overrides):
        self.config = dataclasses.replace(config or EnvConfig(), **overrides)
        self.task = self.config.task_config()
        self.pose_source = pose_source or make_pose_source(self.config.pose_source)
        self.render_mode = render_mode
        n_object, n_background = self.config.perception.n_object, self.config.perception.n_background
        self.observation_space = pc_spaces.observation_space(n_object, n_background)
        self.action_space = pc_spaces.action_space(self.config.legs, n_object)
        self.executor_config = self.config.executor_config()
        self.executor = make_executor(self.config.fidelity, self.executor_config)
        self._rng = np.random.default_rng()
        self._episode_seed = 0
        self.scene: EpisodeScene | None = None
        self._observation: pcpolicy.Observation | None = None
        self._steps = 0
        self.frames: list[np.ndarray] = []  # RGB frames of the last primitive (render_mode='rgb_array')

    # ----------------------------------------------------------------- accessors
    @property
    def sim(self):
        """Returns the legsim Simulator of the current episode."""
        self._require_episode()
        return self.scene.sim

    @property
    def episode(self):
        """Returns the current drawn Episode."""
        self._require_episode()
        return self.scene.episode

    @property
    def observation(self) -> pcpolicy.Observation:
        """Returns the last observation as a pcpolicy.Observation."""
        self._require_episode()
        return self._observation

    def reachable_actions(self, leg: str, point_indices: np.ndarray, motions: np.ndarray) -> np.ndarray:
        """Returns (K,) bool: whether touching object points `point_indices` (K,) of the last observation with
        `leg` and pushing by `motions` (K, 3) in [-1, 1] would pass the controller's reachability test."""
        self._require_episode()
        if leg not in self.config.legs:
            raise ValueError(f"leg {leg!r} is not one of this env's legs {self.config.legs}")
        indices = np.asarray(point_indices, dtype=np.int64)
        contacts = self._observation.object_points[indices].astype(np.float64)
        pushes = np.asarray(motions, dtype=np.float64) * self.executor_config.motion_scale_m
        return self.executor.reachable(self.scene, leg, contacts, pushes)

    def mean_flow(self) -> float:
        """Returns the object's current mean flow to its goal (m), from the simulator's ground truth."""
        self._require_episode()
        scene = self.scene
        return mean_flow(scene.model_points, scene.sim.object_pose(scene.object_name), scene.goal_pose)

    # ----------------------------------------------------------------- gym API
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Draws an episode (seeded), builds its scene, readies the robot and returns the first observation."""
        super().reset(seed=seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
            self._episode_seed = int(seed)
        episode = (options or {}).get("episode")
        if episode is None:
            episode_rng = np.random.default_rng([self._episode_seed, int(self._rng.integers(2**31))])
            episode = sample_episode(self.task, episode_rng, seed=self._episode_seed,
                                     object_names=self._object_names())
        if self.scene is not None:
            self.scene.close()
        self.scene = build_episode_scene(episode, self.task, self.config.sim, self.executor,
                                         seed=int(self._rng.integers(2**31)))
        self._steps = 0
        self.frames = []
        self._observation = self._observe()
        return self._observation.to_dict(), self._info(None)

    def step(self, action):
        """Executes one primitive and returns (observation, reward, terminated, truncated, info)."""
        self._require_episode()
        decoded = pc_spaces.decode_action(action, self.config.legs, self.config.perception.n_object)
        contact = decoded.contact_point(self._observation)
        motion = np.asarray(decoded.motion, dtype=np.float64)

        # Execute the primitive, then let the object come to rest
        self.frames = []
        result = self.executor.execute(self.scene, decoded.leg, contact.astype(np.float64), motion,
                                       frames=self.frames if self.render_mode else None)
        self._steps += 1

        flow = self.mean_flow()
        reward = -flow
        if result.unreachable:
            reward -= self.config.unreachable_penalty
        if result.fell:
            reward -= self.config.fall_penalty
        success = flow < self.task.success_mean_flow_m
        try:
            self._observation = self._observe()
            lost_sight = False
        except PerceptionError:
            lost_sight = True  # the object left the camera's view: nothing more can be done this episode
        terminated = bool(success or result.fell or lost_sight)
        truncated = bool(not terminated and self._steps >= self.task.max_steps)
        info = self._info(result) | {"lost_sight": lost_sight}
        return self._observation.to_dict(), float(reward), terminated, truncated, info

    def render(self):
        """Returns an RGB picture (H, W, 3) uint8 of the scene from the overview camera."""
        self._require_episode()
        return self.scene.sim.render(640, 480)

    def close(self):
        """Releases the simulator."""
        if self.scene is not None:
            self.scene.close()
            self.scene = None

    # ----------------------------------------------------------------- internals
    def _object_names(self) -> tuple[str, ...]:
        if self.task.object_kind != "multi":
            return ()
        from legmanip.scene import object_set_names

        return object_set_names(self.task)

    def _observe(self) -> pcpolicy.Observation:
        scene = self.scene
        noise = legsim.DepthNoise(depth_std_m=0.002, dropout=0.01) if self.config.camera_noise else None
        frame = scene.sim.capture("head", noise=noise)
        perceived = split_clouds(frame, scene.object_name, self.config.perception,
                                 seed=int(self._rng.integers(2**31)))
        relative = self.pose_source.relative_goal_base(scene, perceived.raw_object_points)
        flow = observation_flow(perceived.object_points, relative)
        return pcpolicy.Observation(object_points=perceived.object_points,
                                    background_points=perceived.background_points, goal_flow=flow)

    def _info(self, result: PrimitiveResult | None) -> dict:
        flow = self.mean_flow()
        info = {
            "mean_flow_m": flow,
            "is_success": flow < self.task.success_mean_flow_m,
            "steps": self._steps,
            "unreachable": bool(result.unreachable) if result else False,
            "fell": bool(result.fell) if result else False,
        }
        if result is not None:
            info["primitive"] = result.summary()
        return info

    def _require_episode(self) -> None:
        if self.scene is None:
            raise RuntimeError("call reset() before using the environment")


ENV_IDS = {
    "box-push-fixed": "legmanip/BoxPushFixed-v0",
    "box-push-random": "legmanip/BoxPushRandom-v0",
    "box-flip-push": "legmanip/BoxFlipPush-v0",
    "multi-push-fixed": "legmanip/MultiPushFixed-v0",
    "multi-push-random": "legmanip/MultiPushRandom-v0",
}


def register_envs() -> None:
    """Registers the five tasks with gymnasium (idempotent)."""
    for task, env_id in ENV_IDS.items():
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point="legmanip.env:LegManipEnv", kwargs={"task": task})
