"""Observation and action that pcpolicy speaks, as frozen dataclasses and gymnasium spaces.

Frames and units: every point and flow is in the robot BASE frame (x forward, y left, z up), metres, float32.

Observation (one decision):
    object_points      (N_o, 3)  points on the object to manipulate (N_o >= 1; 400 in the paper).
    background_points  (N_b, 3)  points of the surroundings (ground, other things); context only (400 in the paper).
    goal_flow          (N_o, 3)  per object point, ``T_goal_current @ x - x``: where that point has to go.

Action (one manipulation primitive):
    leg          name of the manipulating leg, one of the policy's ``legs`` (e.g. "FL", or "FL"/"FR").
    point_index  index into ``object_points`` of the contact point.
    motion       (3,) in [-1, 1], base frame; the executor scales it to metres of post-contact motion.

The vector form an environment receives from :class:`pcpolicy.HybridTD3` (see :func:`action_space`) is
``[point_index, leg_index, motion_x, motion_y, motion_z]`` as float32; :func:`decode_action` turns it into an
:class:`Action` so environments never handle the layout themselves.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

OBJECT_POINTS = "object_points"
BACKGROUND_POINTS = "background_points"
GOAL_FLOW = "goal_flow"
OBSERVATION_KEYS = (OBJECT_POINTS, BACKGROUND_POINTS, GOAL_FLOW)

#: Layout of the action vector: indices of its fields.
POINT_INDEX_SLOT = 0
LEG_INDEX_SLOT = 1
MOTION_SLOTS = slice(2, 5)
ACTION_DIM = 5

DEFAULT_N_OBJECT = 400
DEFAULT_N_BACKGROUND = 400
#: Values of the action vector's index slots must be this close to an integer.
_INDEX_TOLERANCE = 1e-3
#: Motion components may overshoot [-1, 1] by this much (float noise) and are then clipped.
_MOTION_TOLERANCE = 1e-4


def _as_points(name: str, value: Any, allow_empty: bool) -> np.ndarray:
    """Validate one (N, 3) float array; returns a read-only float32 copy."""
    array = np.array(value, dtype=np.float32, copy=True)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3), got {array.shape}")
    if array.shape[0] == 0 and not allow_empty:
        raise ValueError(f"{name} is empty: the observation has no object points")
    if not np.all(np.isfinite(array)):
        bad = int(np.count_nonzero(~np.isfinite(array).all(axis=1)))
        raise ValueError(f"{name} contains NaN or infinite values ({bad} rows)")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, kw_only=True)
class Observation:
    """Point-cloud observation in the robot base frame (see module docstring for shapes)."""

    object_points: np.ndarray
    background_points: np.ndarray
    goal_flow: np.ndarray

    def __post_init__(self) -> None:
        object_points = _as_points(OBJECT_POINTS, self.object_points, allow_empty=False)
        background_points = _as_points(BACKGROUND_POINTS, self.background_points, allow_empty=True)
        goal_flow = _as_points(GOAL_FLOW, self.goal_flow, allow_empty=False)
        if goal_flow.shape != object_points.shape:
            raise ValueError(
                f"goal_flow must match object_points' shape {object_points.shape}, got {goal_flow.shape}"
            )
        object.__setattr__(self, "object_points", object_points)
        object.__setattr__(self, "background_points", background_points)
        object.__setattr__(self, "goal_flow", goal_flow)

    @property
    def n_object(self) -> int:
        """Number of object points N_o."""
        return int(self.object_points.shape[0])

    @property
    def n_background(self) -> int:
        """Number of background points N_b."""
        return int(self.background_points.shape[0])

    def to_dict(self) -> dict[str, np.ndarray]:
        """The observation as the gymnasium Dict-space sample (fresh arrays)."""
        return {
            OBJECT_POINTS: self.object_points.copy(),
            BACKGROUND_POINTS: self.background_points.copy(),
            GOAL_FLOW: self.goal_flow.copy(),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Observation:
        """Build from a dict with the keys of :func:`observation_space`; unknown or missing keys raise."""
        missing = [k for k in OBSERVATION_KEYS if k not in data]
        if missing:
            raise KeyError(f"observation dict lacks keys {missing}; needs {list(OBSERVATION_KEYS)}")
        extra = [k for k in data if k not in OBSERVATION_KEYS]
        if extra:
            raise KeyError(f"observation dict has unknown keys {extra}; expected {list(OBSERVATION_KEYS)}")
        return cls(
            object_points=data[OBJECT_POINTS],
            background_points=data[BACKGROUND_POINTS],
            goal_flow=data[GOAL_FLOW],
        )

    def mean_flow(self) -> float:
        """Mean goal-flow length in metres (the task's error; success is < 0.03 m)."""
        return float(np.linalg.norm(self.goal_flow, axis=1).mean())


@dataclass(frozen=True, kw_only=True)
class Action:
    """One primitive: which leg, which object point to touch, and the post-contact motion in [-1, 1]^3."""

    leg: str
    point_index: int
    motion: np.ndarray

    def __post_init__(self) -> None:
        if not isinstance(self.leg, str) or not self.leg:
            raise ValueError(f"leg must be a non-empty leg name, got {self.leg!r}")
        if isinstance(self.point_index, bool) or not isinstance(self.point_index, (int, np.integer)):
            raise TypeError(f"point_index must be an int, got {type(self.point_index).__name__}")
        if int(self.point_index) < 0:
            raise ValueError(f"point_index must be >= 0, got {self.point_index}")
        motion = np.array(self.motion, dtype=np.float32, copy=True)
        if motion.shape != (3,):
            raise ValueError(f"motion must have shape (3,), got {motion.shape}")
        if not np.all(np.isfinite(motion)):
            raise ValueError(f"motion contains NaN or infinite values: {motion}")
        if np.any(np.abs(motion) > 1.0 + _MOTION_TOLERANCE):
            raise ValueError(f"motion must lie in [-1, 1], got {motion}")
        motion = np.clip(motion, -1.0, 1.0)
        motion.setflags(write=False)
        object.__setattr__(self, "point_index", int(self.point_index))
        object.__setattr__(self, "motion", motion)

    def contact_point(self, observation: Observation) -> np.ndarray:
        """The contact point (3,) in the base frame, picked from ``observation.object_points``."""
        if self.point_index >= observation.n_object:
            raise IndexError(
                f"point_index {self.point_index} out of range for {observation.n_object} object points"
            )
        return observation.object_points[self.point_index].copy()


def _check_legs(legs: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    legs = tuple(legs)
    if not legs:
        raise ValueError("legs must name at least one leg")
    if len(set(legs)) != len(legs):
        raise ValueError(f"legs must be distinct, got {legs}")
    for leg in legs:
        if not isinstance(leg, str) or not leg:
            raise ValueError(f"leg names must be non-empty strings, got {leg!r}")
    return legs


def observation_space(
    n_object: int = DEFAULT_N_OBJECT, n_background: int = DEFAULT_N_BACKGROUND
) -> gym.spaces.Dict:
    """Gymnasium Dict space: object_points (N_o,3), background_points (N_b,3), goal_flow (N_o,3), float32, m."""
    if n_object < 1:
        raise ValueError(f"n_object must be >= 1, got {n_object}")
    if n_background < 0:
        raise ValueError(f"n_background must be >= 0, got {n_background}")
    inf = np.float32(np.inf)
    return gym.spaces.Dict(
        {
            OBJECT_POINTS: gym.spaces.Box(-inf, inf, shape=(n_object, 3), dtype=np.float32),
            BACKGROUND_POINTS: gym.spaces.Box(-inf, inf, shape=(n_background, 3), dtype=np.float32),
            GOAL_FLOW: gym.spaces.Box(-inf, inf, shape=(n_object, 3), dtype=np.float32),
        }
    )


def action_space(
    legs: tuple[str, ...] | list[str] = ("FL",), n_object: int = DEFAULT_N_OBJECT
) -> gym.spaces.Box:
    """Box (5,) float32 that HybridTD3's env receives: [point_index, leg_index, motion (3) in [-1, 1]].

    The index slots hold integral values in [0, n_object - 1] and [0, len(legs) - 1].
    """
    legs = _check_legs(legs)
    if n_object < 1:
        raise ValueError(f"n_object must be >= 1, got {n_object}")
    low = np.array([0, 0, -1, -1, -1], dtype=np.float32)
    high = np.array([n_object - 1, len(legs) - 1, 1, 1, 1], dtype=np.float32)
    return gym.spaces.Box(low=low, high=high, dtype=np.float32)


def encode_action(
    action: Action, legs: tuple[str, ...] | list[str], n_object: int | None = None
) -> np.ndarray:
    """Action -> (5,) float32 vector of :func:`action_space`; unknown leg or out-of-range index raise."""
    legs = _check_legs(legs)
    if action.leg not in legs:
        raise ValueError(f"unknown leg {action.leg!r}; this policy's legs are {legs}")
    if n_object is not None and action.point_index >= n_object:
        raise IndexError(f"point_index {action.point_index} out of range for {n_object} object points")
    vector = np.zeros(ACTION_DIM, dtype=np.float32)
    vector[POINT_INDEX_SLOT] = action.point_index
    vector[LEG_INDEX_SLOT] = legs.index(action.leg)
    vector[MOTION_SLOTS] = action.motion
    return vector


def decode_action(vector: Any, legs: tuple[str, ...] | list[str], n_object: int | None = None) -> Action:
    """(5,) vector of :func:`action_space` -> Action; wrong shape, NaN, non-integral or bad index raise."""
    legs = _check_legs(legs)
    array = np.asarray(vector, dtype=np.float64)
    if array.shape != (ACTION_DIM,):
        raise ValueError(f"action vector must have shape ({ACTION_DIM},), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"action vector contains NaN or infinite values: {array}")
    indices = array[[POINT_INDEX_SLOT, LEG_INDEX_SLOT]]
    rounded = np.rint(indices)
    if np.any(np.abs(indices - rounded) > _INDEX_TOLERANCE):
        raise ValueError(f"action index slots must be integral, got point {indices[0]}, leg {indices[1]}")
    point_index, leg_index = int(rounded[0]), int(rounded[1])
    if not 0 <= leg_index < len(legs):
        raise IndexError(f"leg index {leg_index} out of range for legs {legs}")
    if point_index < 0 or (n_object is not None and point_index >= n_object):
        raise IndexError(f"point_index {point_index} out of range for {n_object} object points")
    return Action(leg=legs[leg_index], point_index=point_index, motion=array[MOTION_SLOTS])


def validate_observation_batch(observations: dict[str, np.ndarray], n_object: int, n_background: int) -> None:
    """Check a batched observation dict (B, N, 3) per key: keys, shapes and finiteness; raises ValueError."""
    missing = [k for k in OBSERVATION_KEYS if k not in observations]
    if missing:
        raise KeyError(f"observation lacks keys {missing}; needs {list(OBSERVATION_KEYS)}")
    expected = {OBJECT_POINTS: n_object, BACKGROUND_POINTS: n_background, GOAL_FLOW: n_object}
    batch = None
    for key, n in expected.items():
        value = np.asarray(observations[key])
        if value.ndim != 3 or value.shape[1:] != (n, 3):
            raise ValueError(f"{key} must have shape (B, {n}, 3), got {value.shape}")
        if batch is None:
            batch = value.shape[0]
        elif value.shape[0] != batch:
            raise ValueError(f"{key} has batch size {value.shape[0]}, others {batch}")
        if not np.all(np.isfinite(value)):
            raise ValueError(f"{key} contains NaN or infinite values")
