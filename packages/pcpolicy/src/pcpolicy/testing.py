"""A small fast environment that speaks pcpolicy's spaces (no simulator), and an evaluation loop.

:class:`PushBoxEnv`: a box lies on the ground in front of the robot; the goal is a planar translation of it.
Frames as everywhere: robot base frame (x forward, y left, z up), metres. Each step the observation holds the
box's surface points visible from the head camera (faces turned toward it; never the far side or the bottom),
ground points of a fixed patch in front of the robot (the camera's view, minus the box's footprint), and the
goal flow of every object point. The action's contact point and motion move the box by a quasi-static push
model, so where you push matters:

* a side face moves only when the motion pushes into it: translation = push depth along the face's inward
  normal plus Coulomb-limited tangential drag (friction ``tangential_friction``); lifting the foot
  (motion z > 0) loses part of the push;
* the top face moves only when pressed (motion z < 0): friction drags the box along the horizontal motion;
* an off-centre contact yaws the box (torque about its centre / radius of gyration^2, ``rotation_gain``);
* the farther the contact from the leg's side (``leg_lateral_offsets``), the weaker the push.

Reward -mean flow (m); success (terminates) at mean flow < ``success_threshold``; truncation at ``max_steps``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from .spaces import (
    BACKGROUND_POINTS,
    GOAL_FLOW,
    OBJECT_POINTS,
    Observation,
    action_space,
    decode_action,
    encode_action,
    observation_space,
)

#: Box faces in the box frame: outward normal and the two in-face axes (x, y, z = length, width, height).
_FACES = (
    (np.array([1.0, 0.0, 0.0]), 1, 2),
    (np.array([-1.0, 0.0, 0.0]), 1, 2),
    (np.array([0.0, 1.0, 0.0]), 0, 2),
    (np.array([0.0, -1.0, 0.0]), 0, 2),
    (np.array([0.0, 0.0, 1.0]), 0, 1),
)


@dataclass(frozen=True, kw_only=True)
class PushBoxConfig:
    """Task and push-model parameters (defaults: the paper's "box push, random goal" ranges)."""

    n_object: int = 400
    n_background: int = 400
    legs: tuple[str, ...] = ("FL",)
    max_steps: int = 7
    size_range: tuple[tuple[float, float], ...] = ((0.05, 0.10), (0.05, 0.10), (0.04, 0.08))  # L, W, H
    goal_x_range: tuple[float, float] = (0.10, 0.20)
    goal_y_range: tuple[float, float] = (-0.05, 0.05)
    yaw_range_deg: tuple[float, float] = (-15.0, 15.0)
    object_x_range: tuple[float, float] = (0.40, 0.45)
    object_y_range: tuple[float, float] = (-0.05, 0.05)
    ground_z: float = -0.28
    camera_position: tuple[float, float, float] = (0.24, 0.0, 0.14)
    ground_patch: tuple[float, float, float, float] = (0.20, 0.90, -0.35, 0.35)  # x_min, x_max, y_min, y_max
    motion_scale: float = 0.12
    tangential_friction: float = 0.5
    top_drag: float = 0.15
    rotation_gain: float = 0.5
    max_yaw_step: float = 0.8
    leg_lateral_offsets: dict[str, float] = field(default_factory=lambda: {"FL": 0.13, "FR": -0.13})
    leg_reach_width: float = 0.3
    point_noise: float = 0.0
    success_threshold: float = 0.03

    def __post_init__(self) -> None:
        if self.n_object < 4:
            raise ValueError(f"n_object must be >= 4, got {self.n_object}")
        if self.max_steps < 1:
            raise ValueError(f"max_steps must be >= 1, got {self.max_steps}")
        if self.motion_scale <= 0:
            raise ValueError(f"motion_scale must be > 0, got {self.motion_scale}")


def selftest_env_config(
    n_object: int = 400, n_background: int = 400, legs: tuple[str, ...] = ("FL",)
) -> PushBoxConfig:
    """Self-test task: random goals 6-14 cm ahead, +-3 cm sideways, yaw +-10 deg, 4 steps."""
    return PushBoxConfig(
        n_object=n_object,
        n_background=n_background,
        legs=legs,
        max_steps=4,
        goal_x_range=(0.06, 0.14),
        goal_y_range=(-0.03, 0.03),
        yaw_range_deg=(-10.0, 10.0),
    )


def tiny_env_config() -> PushBoxConfig:
    """Tiny task for fast tests: one box size, goal 8 cm ahead, no yaw, 32 + 32 points, 3 steps."""
    return PushBoxConfig(
        n_object=32,
        n_background=32,
        max_steps=3,
        size_range=((0.08, 0.08), (0.08, 0.08), (0.06, 0.06)),
        goal_x_range=(0.08, 0.08),
        goal_y_range=(0.0, 0.0),
        yaw_range_deg=(0.0, 0.0),
        object_y_range=(-0.02, 0.02),
    )


def _rotation_z(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class PushBoxEnv(gym.Env):
    """Box pushing on a plane with pcpolicy's observation and action spaces (see module docstring)."""

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, config: PushBoxConfig | None = None, seed: int | None = None):
        super().__init__()
        self.config = config or PushBoxConfig()
        self.observation_space = observation_space(self.config.n_object, self.config.n_background)
        self.action_space = action_space(self.config.legs, self.config.n_object)
        self._rng = np.random.default_rng(seed)
        self._size = np.zeros(3)
        self._centre = np.zeros(2)
        self._yaw = 0.0
        self._goal_centre = np.zeros(2)
        self._goal_yaw = 0.0
        self._steps = 0
        self._local_points = np.zeros((0, 3))
        self._local_normals = np.zeros((0, 3))

    # -- accessors ------------------------------------------------------------------------------------------

    @property
    def box_pose(self) -> tuple[np.ndarray, float]:
        """Current box centre (2,) on the ground (base frame, m) and yaw (rad)."""
        return self._centre.copy(), float(self._yaw)

    @property
    def goal_pose(self) -> tuple[np.ndarray, float]:
        """Goal box centre (2,) and yaw (rad)."""
        return self._goal_centre.copy(), float(self._goal_yaw)

    @property
    def box_size(self) -> np.ndarray:
        """Box length, width, height (3,) in m."""
        return self._size.copy()

    # -- geometry -------------------------------------------------------------------------------------------

    def _to_base(self, local: np.ndarray, centre: np.ndarray, yaw: float) -> np.ndarray:
        offset = np.array([centre[0], centre[1], self.config.ground_z])
        return local @ _rotation_z(yaw).T + offset

    def _visible_faces(self) -> list[tuple[np.ndarray, int, int]]:
        camera = np.asarray(self.config.camera_position)
        rotation = _rotation_z(self._yaw)
        faces = []
        for normal, u, v in _FACES:
            centre_local = normal * self._size / 2 + np.array([0.0, 0.0, self._size[2] / 2])
            centre = self._to_base(centre_local, self._centre, self._yaw)
            if (rotation @ normal) @ (camera - centre) > 0:
                faces.append((normal, u, v))
        return faces

    def _sample_surface(self) -> None:
        """Sample the object points (box frame, z from the ground) on the faces the camera sees."""
        cfg = self.config
        faces = self._visible_faces()
        areas = np.array([self._size[u] * self._size[v] for _, u, v in faces])
        counts = self._rng.multinomial(cfg.n_object, areas / areas.sum())
        points, normals = [], []
        for (normal, u, v), count in zip(faces, counts, strict=False):
            uv = self._rng.uniform(-0.5, 0.5, size=(count, 2))
            local = np.tile(normal * self._size / 2, (count, 1))
            local[:, u] = uv[:, 0] * self._size[u]
            local[:, v] = uv[:, 1] * self._size[v]
            local[:, 2] += self._size[2] / 2
            points.append(local)
            normals.append(np.tile(normal, (count, 1)))
        self._local_points = np.concatenate(points)
        self._local_normals = np.concatenate(normals)

    def _background(self) -> np.ndarray:
        cfg = self.config
        x_min, x_max, y_min, y_max = cfg.ground_patch
        points = np.zeros((0, 2))
        inverse = _rotation_z(-self._yaw)[:2, :2]
        while points.shape[0] < cfg.n_background:
            candidates = self._rng.uniform([x_min, y_min], [x_max, y_max], size=(2 * cfg.n_background + 8, 2))
            local = (candidates - self._centre) @ inverse.T
            outside = np.any(np.abs(local) > self._size[:2] / 2, axis=1)
            points = np.concatenate([points, candidates[outside]])
        points = points[: cfg.n_background]
        return np.column_stack([points, np.full(len(points), cfg.ground_z)])

    def _flow(self, local: np.ndarray) -> np.ndarray:
        current = self._to_base(local, self._centre, self._yaw)
        goal = self._to_base(local, self._goal_centre, self._goal_yaw)
        return goal - current

    def mean_flow(self) -> float:
        """Mean goal-flow length (m) over the whole box surface (a fixed 5x5 grid per face + bottom)."""
        grid = np.linspace(-0.5, 0.5, 5)
        samples = []
        for normal, u, v in (*_FACES, (np.array([0.0, 0.0, -1.0]), 0, 1)):
            for a in grid:
                for b in grid:
                    local = normal * self._size / 2
                    local[u], local[v] = a * self._size[u], b * self._size[v]
                    local[2] += self._size[2] / 2
                    samples.append(local)
        return float(np.linalg.norm(self._flow(np.array(samples)), axis=1).mean())

    def observation(self) -> dict[str, np.ndarray]:
        """Current observation dict (resamples the visible surface and the ground)."""
        cfg = self.config
        self._sample_surface()
        object_points = self._to_base(self._local_points, self._centre, self._yaw)
        background = self._background()
        flow = self._flow(self._local_points)
        if cfg.point_noise > 0:
            object_points = object_points + self._rng.normal(0, cfg.point_noise, object_points.shape)
            background = background + self._rng.normal(0, cfg.point_noise, background.shape)
        return {
            OBJECT_POINTS: object_points.astype(np.float32),
            BACKGROUND_POINTS: background.astype(np.float32),
            GOAL_FLOW: flow.astype(np.float32),
        }

    # -- gymnasium API --------------------------------------------------------------------------------------

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict]:
        """New box, pose and goal; returns (observation, info)."""
        super().reset(seed=seed)
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        cfg = self.config
        self._size = np.array([self._rng.uniform(lo, hi) for lo, hi in cfg.size_range])
        self._centre = np.array(
            [self._rng.uniform(*cfg.object_x_range), self._rng.uniform(*cfg.object_y_range)]
        )
        self._yaw = float(np.radians(self._rng.uniform(*cfg.yaw_range_deg)))
        self._goal_centre = self._centre + np.array(
            [self._rng.uniform(*cfg.goal_x_range), self._rng.uniform(*cfg.goal_y_range)]
        )
        self._goal_yaw = self._yaw
        self._steps = 0
        return self.observation(), {"mean_flow": self.mean_flow()}

    def push(self, point_index: int, leg: str, motion: np.ndarray) -> tuple[np.ndarray, float]:
        """Apply the push model; returns the box translation (2,) and yaw change of this primitive."""
        cfg = self.config
        rotation = _rotation_z(self._yaw)
        point = self._to_base(self._local_points[point_index], self._centre, self._yaw)
        normal = rotation @ self._local_normals[point_index]
        move = np.asarray(motion, dtype=np.float64) * cfg.motion_scale
        lateral = cfg.leg_lateral_offsets.get(leg, 0.0)
        reach = np.exp(-(((point[1] - lateral) / cfg.leg_reach_width) ** 2))
        horizontal = move[:2]
        if normal[2] > 0.5:  # top face: friction drag when pressing down
            press = np.clip(-motion[2], 0.0, 1.0)
            translation = cfg.top_drag * press * horizontal
        else:
            inward = -normal[:2] / np.linalg.norm(normal[:2])
            depth = max(0.0, float(horizontal @ inward))
            tangential = horizontal - (horizontal @ inward) * inward
            limit = cfg.tangential_friction * depth
            norm_t = np.linalg.norm(tangential)
            if norm_t > limit:
                tangential = tangential * (limit / norm_t)
            lift_loss = 1.0 - 0.5 * np.clip(motion[2], 0.0, 1.0)
            translation = lift_loss * (depth * inward + tangential)
        translation = reach * translation
        lever = point[:2] - self._centre
        gyration2 = (self._size[0] ** 2 + self._size[1] ** 2) / 12.0
        torque = lever[0] * translation[1] - lever[1] * translation[0]
        yaw_change = float(
            np.clip(cfg.rotation_gain * torque / gyration2, -cfg.max_yaw_step, cfg.max_yaw_step)
        )
        self._centre = self._centre + translation
        self._yaw += yaw_change
        return translation, yaw_change

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool, dict]:
        """Decode the action vector, push, observe; reward -mean flow, success at < threshold."""
        cfg = self.config
        decoded = decode_action(action, cfg.legs, cfg.n_object)
        translation, yaw_change = self.push(decoded.point_index, decoded.leg, decoded.motion)
        self._steps += 1
        flow = self.mean_flow()
        success = flow < cfg.success_threshold
        info = {
            "is_success": bool(success),
            "mean_flow": flow,
            "translation": translation,
            "yaw_change": yaw_change,
        }
        truncated = not success and self._steps >= cfg.max_steps
        return self.observation(), -flow, bool(success), bool(truncated), info


def make_push_vec_env(n_envs: int = 1, config: PushBoxConfig | None = None, seed: int = 0) -> Any:
    """DummyVecEnv of Monitor-wrapped PushBoxEnvs (env i seeded ``seed + i``) for HybridTD3."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv

    def factory(i: int):
        return lambda: Monitor(PushBoxEnv(config, seed=seed + i), info_keywords=("is_success",))

    vec = DummyVecEnv([factory(i) for i in range(n_envs)])
    vec.seed(seed)
    return vec


@dataclass(frozen=True)
class EvaluationResult:
    """Success rate, mean final flow (m) and mean steps over ``episodes`` episodes."""

    success_rate: float
    mean_final_flow: float
    mean_steps: float
    episodes: int


def evaluate(
    policy: Any, config: PushBoxConfig | None = None, episodes: int = 50, seed: int = 10_000
) -> EvaluationResult:
    """Run ``policy.act(Observation)`` on fresh PushBoxEnv episodes (episode i seeded ``seed + i``)."""
    env = PushBoxEnv(config)
    successes, flows, steps = [], [], []
    for episode in range(episodes):
        obs, _ = env.reset(seed=seed + episode)
        done = False
        n = 0
        info: dict[str, Any] = {}
        while not done:
            action = policy.act(Observation.from_dict(obs))
            obs, _, terminated, truncated, info = env.step(
                encode_action(action, env.config.legs, env.config.n_object)
            )
            done = terminated or truncated
            n += 1
        successes.append(info["is_success"])
        flows.append(info["mean_flow"])
        steps.append(n)
    return EvaluationResult(float(np.mean(successes)), float(np.mean(flows)), float(np.mean(steps)), episodes)
