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

    def contact_and_swing_progress(self, t: float) -> tuple[np.ndarray, list[float]]:
        """contact(t) and swing_progress(t) (as a list) together, in scalar arithmetic: the per-tick call."""
        cfg = self.config
        elapsed = (float(t) - self.start_time) / cfg.period
        duty = cfg.duty
        phases = [(elapsed - offset) % 1.0 for offset in cfg.offsets]
        progress = [0.0 if phase < duty else (phase - duty) / (1.0 - duty) for phase in phases]
        return np.array([phase < duty for phase in phases]), progress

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
    # Scalar arithmetic: called for every swing leg at every control tick.
    hx, hy, _ = (float(v) for v in hip_world)
    bx, by, _ = (float(v) for v in base_pos)
    vx, vy, _ = (float(v) for v in base_vel)
    dx, dy, _ = (float(v) for v in desired_vel)
    # Commanded hip velocity: v_des + yaw_rate e_z x (hip - base).
    cx, cy = dx - yaw_rate * (hy - by), dy + yaw_rate * (hx - bx)
    lead = swing_time_left + stance_duration / 2.0
    return np.array([hx + cx * lead + gain * (vx - dx), hy + cy * lead + gain * (vy - dy), float(ground_height)])


def bezier_swing(start: np.ndarray, end: np.ndarray, height: float, s: float,
                 duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Swing-foot position (3,) and velocity (3,) at progress s in [0,1] of a swing lasting duration (s).

    Both are quintic Bezier curves. Horizontal: control points (start x3, end x3), so velocity and
    acceleration vanish at both ends. Vertical: (z0, z0, c, c, z1, z1) with c chosen so that the foot is
    `height` above the higher end point at mid-swing; vertical speed is zero at lift-off and touch-down.
    """
    x0, y0, z0 = (float(v) for v in start)
    x1, y1, z1 = (float(v) for v in end)
    s = min(max(float(s), 0.0), 1.0)
    r = 1.0 - s
    top = max(z0, z1) + height
    c = (32.0 * top - 6.0 * z0 - 6.0 * z1) / 20.0  # Bernstein weights at s = 1/2: 6/32, 20/32, 6/32
    s2, s3, r2 = s * s, s * s * s, r * r
    shape = 10 * s3 * r2 + 5 * s3 * s * r + s3 * s2
    rate = 30 * s2 * r2 / duration
    z = z0 * (r2 * r2 * r + 5 * s * r2 * r2) + c * (10 * s2 * r2 * r + 10 * s3 * r2) + z1 * (5 * s3 * s * r + s3 * s2)
    vz = 5.0 * ((c - z0) * 4 * s * r2 * r + (z1 - c) * 4 * s3 * r) / duration
    pos = np.array([x0 + (x1 - x0) * shape, y0 + (y1 - y0) * shape, z])
    vel = np.array([(x1 - x0) * rate, (y1 - y0) * rate, vz])
    return pos, vel


def min_jerk(start: np.ndarray, end: np.ndarray, s: float, duration: float) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-jerk interpolation: position and velocity at progress s in [0,1] over duration (s)."""
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    s = float(np.clip(s, 0.0, 1.0))
    shape = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    rate = (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / duration
    return start + (end - start) * shape, (end - start) * rate
