"""Gait schedule, Raibert footholds and Bezier swing trajectories (plain arrays, world frame)."""

from __future__ import annotations

import dataclasses
from math import comb

import numpy as np

__all__ = ["GaitConfig", "GaitSchedule", "raibert_foothold", "bezier_swing", "min_jerk"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class GaitConfig:
    """Periodic gait: period (s), stance fraction, per-leg phase offsets (fraction of a period)."""

    period: float = 0.4
    duty: float = 0.5
    offsets: tuple[float, float, float, float] = (0.0, 0.5, 0.5, 0.0)  # trot: FL+RR, then FR+RL
    swing_height: float = 0.06  # m, Bezier apex above the lift-off/touch-down line
    raibert_gain: float = 0.03  # s, velocity-error feedback of the foothold

    def __post_init__(self):
        if not (self.period > 0 and 0 < self.duty < 1 and len(self.offsets) == 4):
            raise ValueError(f"invalid gait: {self}")


class GaitSchedule:
    """Contact flags and swing phases of a periodic gait started at time start_time (s)."""

    def __init__(self, config: GaitConfig | None = None, start_time: float = 0.0):
        self.config = config or GaitConfig()
        self.start_time = float(start_time)

    def _phase(self, t: float | np.ndarray) -> np.ndarray:
        cfg = self.config
        elapsed = (np.asarray(t, dtype=np.float64)[..., None] - self.start_time) / cfg.period
        return np.mod(elapsed - np.asarray(cfg.offsets), 1.0)

    def contact(self, t: float) -> np.ndarray:
        """(4,) bool: which legs are in stance at time t."""
        return self._phase(t) < self.config.duty

    def horizon(self, t0: float, n: int, dt: float) -> np.ndarray:
        """(n, 4) bool contact flags at the midpoints of n steps of dt starting at t0."""
        times = t0 + (np.arange(n) + 0.5) * dt
        return self._phase(times) < self.config.duty

    def swing_progress(self, t: float) -> np.ndarray:
        """(4,) in [0, 1]: progress through the current swing (0 for stance legs)."""
        cfg = self.config
        phase = self._phase(t)
        return np.where(phase < cfg.duty, 0.0, (phase - cfg.duty) / (1.0 - cfg.duty))

    def stance_progress(self, t: float) -> np.ndarray:
        """(4,) in [0, 1]: progress through the current stance (1 for swing legs)."""
        phase = self._phase(t)
        return np.where(phase < self.config.duty, phase / self.config.duty, 1.0)

    @property
    def stance_duration(self) -> float:
        """Stance time per cycle, s."""
        return self.config.period * self.config.duty

    @property
    def swing_duration(self) -> float:
        """Swing time per cycle, s."""
        return self.config.period * (1.0 - self.config.duty)


def raibert_foothold(hip_world: np.ndarray, base_pos: np.ndarray, base_vel: np.ndarray, desired_vel: np.ndarray,
                     yaw_rate: float, stance_duration: float, swing_time_left: float, gain: float = 0.03,
                     ground_height: float = 0.0) -> np.ndarray:
    """Touch-down point (3,) in the world for a leg whose hip is at hip_world (3,) now.

    The hip is carried forward by the commanded base motion (velocity plus yaw rate about base_pos) for the
    rest of the swing; then the Raibert rule p = v T_stance / 2 + k (v - v_des) (motion_imitation's form)
    centres the stance under the hip. base_pos, base_vel, desired_vel: (3,) world, m and m/s; yaw_rate: rad/s.
    """
    hip_world = np.asarray(hip_world, dtype=np.float64)
    v = np.asarray(base_vel, dtype=np.float64)
    v_des = np.asarray(desired_vel, dtype=np.float64)
    offset = hip_world - np.asarray(base_pos, dtype=np.float64)
    turning = np.cross([0.0, 0.0, yaw_rate], offset)
    hip_future = hip_world + (v_des + turning) * swing_time_left
    foothold = hip_future + (v_des + turning) * stance_duration / 2.0 + gain * (v - v_des)
    foothold[2] = ground_height
    return foothold


def _bezier(points: np.ndarray, s: float) -> tuple[np.ndarray, np.ndarray]:
    """Position and d/ds of a Bezier curve with control points (n+1, d) at s in [0, 1]."""
    n = points.shape[0] - 1
    pos = sum(comb(n, i) * (1 - s) ** (n - i) * s ** i * points[i] for i in range(n + 1))
    deriv = n * sum(comb(n - 1, i) * (1 - s) ** (n - 1 - i) * s ** i * (points[i + 1] - points[i])
                    for i in range(n))
    return pos, deriv


def bezier_swing(start: np.ndarray, end: np.ndarray, height: float, s: float,
                 duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Swing-foot position (3,) and velocity (3,) at progress s in [0,1] of a swing lasting duration (s).

    Horizontal motion: a quintic Bezier with zero end velocities and accelerations; vertical: a Bezier rising
    `height` above the higher end point at mid-swing, with zero vertical speed at lift-off and touch-down.
    """
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    s = float(np.clip(s, 0.0, 1.0))
    horizontal = np.array([start, start, start, end, end, end])
    pos_h, d_h = _bezier(horizontal, s)
    top = max(start[2], end[2]) + height
    # Control heights chosen so that the apex is at `height` above the higher end: z(0.5) = top.
    vertical = np.array([[start[2]], [start[2]], [top + (top - start[2]) / 2.0], [top + (top - end[2]) / 2.0],
                         [end[2]], [end[2]]])
    # Rescale the two middle control points so that the curve peaks exactly at `top` when s = 0.5.
    base_half, _ = _bezier(np.array([[start[2]], [start[2]], [0.0], [0.0], [end[2]], [end[2]]]), 0.5)
    unit_half, _ = _bezier(np.array([[0.0], [0.0], [1.0], [1.0], [0.0], [0.0]]), 0.5)
    mid = (top - base_half[0]) / unit_half[0]
    vertical[2, 0] = vertical[3, 0] = mid
    pos_v, d_v = _bezier(vertical, s)
    pos = np.array([pos_h[0], pos_h[1], pos_v[0]])
    vel = np.array([d_h[0], d_h[1], d_v[0]]) / duration
    return pos, vel


def min_jerk(start: np.ndarray, end: np.ndarray, s: float, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk interpolation: position and velocity at progress s in [0,1] over duration (s)."""
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    s = float(np.clip(s, 0.0, 1.0))
    shape = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    rate = (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / duration
    return start + (end - start) * shape, (end - start) * rate
