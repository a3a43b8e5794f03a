"""Gait schedule, Raibert footholds and Bezier swing trajectories (plain arrays, world frame)."""

from __future__ import annotations

import dataclasses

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
    turning = np.array([-yaw_rate * offset[1], yaw_rate * offset[0], 0.0])  # yaw_rate e_z x offset
    hip_future = hip_world + (v_des + turning) * swing_time_left
    foothold = hip_future + (v_des + turning) * stance_duration / 2.0 + gain * (v - v_des)
    foothold[2] = ground_height
    return foothold


def bezier_swing(start: np.ndarray, end: np.ndarray, height: float, s: float,
                 duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Swing-foot position (3,) and velocity (3,) at progress s in [0,1] of a swing lasting duration (s).

    Both are quintic Bezier curves. Horizontal: control points (start x3, end x3), so velocity and
    acceleration vanish at both ends. Vertical: (z0, z0, c, c, z1, z1) with c chosen so that the foot is
    `height` above the higher end point at mid-swing; vertical speed is zero at lift-off and touch-down.
    """
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    s = min(max(float(s), 0.0), 1.0)
    r = 1.0 - s
    z0, z1 = start[2], end[2]
    top = max(z0, z1) + height
    c = (32.0 * top - 6.0 * z0 - 6.0 * z1) / 20.0  # Bernstein weights at s = 1/2: 6/32, 20/32, 6/32
    shape = 10 * s ** 3 * r ** 2 + 5 * s ** 4 * r + s ** 5
    shape_rate = 30 * s ** 2 * r ** 2
    pos = start + (end - start) * shape
    vel = (end - start) * (shape_rate / duration)
    b = (r ** 5, 5 * s * r ** 4, 10 * s ** 2 * r ** 3, 10 * s ** 3 * r ** 2, 5 * s ** 4 * r, s ** 5)
    pos[2] = z0 * (b[0] + b[1]) + c * (b[2] + b[3]) + z1 * (b[4] + b[5])
    vel[2] = 5.0 * ((c - z0) * 4 * s * r ** 3 + (z1 - c) * 4 * s ** 3 * r) / duration
    return pos, vel


def min_jerk(start: np.ndarray, end: np.ndarray, s: float, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk interpolation: position and velocity at progress s in [0,1] over duration (s)."""
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    s = float(np.clip(s, 0.0, 1.0))
    shape = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    rate = (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / duration
    return start + (end - start) * shape, (end - start) * rate
