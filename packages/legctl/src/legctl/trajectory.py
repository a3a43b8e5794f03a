"""Piecewise foot trajectories in the world frame (min-jerk and constant-speed segments)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .gait import min_jerk

__all__ = ["Segment", "FootTrajectory"]


@dataclasses.dataclass(frozen=True, kw_only=True)
class Segment:
    """One leg of a foot path: from start to end (3,) world, over duration s, `min_jerk` or `linear`."""

    start: np.ndarray
    end: np.ndarray
    duration: float
    profile: str = "min_jerk"
    label: str = ""

    def __post_init__(self):
        if self.profile not in ("min_jerk", "linear"):
            raise ValueError(f"unknown segment profile {self.profile!r}")
        if not self.duration > 0:
            raise ValueError(f"segment duration must be positive, got {self.duration}")

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position and velocity (3,) at time t (s) since the segment began."""
        s = np.clip(t / self.duration, 0.0, 1.0)
        if self.profile == "min_jerk":
            return min_jerk(self.start, self.end, s, self.duration)
        vel = (self.end - self.start) / self.duration if s < 1.0 else np.zeros(3)
        return self.start + (self.end - self.start) * s, vel


class FootTrajectory:
    """A sequence of segments started at start_time (s); holds the last point once finished."""

    def __init__(self, segments: list[Segment], start_time: float):
        if not segments:
            raise ValueError("a foot trajectory needs at least one segment")
        self.segments = list(segments)
        self.start_time = float(start_time)
        self._ends = np.cumsum([seg.duration for seg in self.segments])

    @property
    def duration(self) -> float:
        """Total duration, s."""
        return float(self._ends[-1])

    def finished(self, t: float) -> bool:
        """Whether time t (s) is past the last segment."""
        return t - self.start_time >= self.duration

    def segment_at(self, t: float) -> Segment:
        """The segment active at time t."""
        i = int(np.searchsorted(self._ends, t - self.start_time, side="right"))
        return self.segments[min(i, len(self.segments) - 1)]

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Desired position and velocity (3,) world at time t (s)."""
        local = t - self.start_time
        i = int(np.searchsorted(self._ends, local, side="right"))
        if i >= len(self.segments):
            return self.segments[-1].end.copy(), np.zeros(3)
        begin = self._ends[i - 1] if i > 0 else 0.0
        return self.segments[i].sample(local - begin)
