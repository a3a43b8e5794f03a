"""Piecewise foot trajectories in the world frame (min-jerk and constant-speed segments)."""

from __future__ import annotations

import bisect
import dataclasses

import numpy as np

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
        start = np.asarray(self.start, dtype=np.float64)
        end = np.asarray(self.end, dtype=np.float64)
        if start.shape != (3,) or end.shape != (3,) or not np.all(np.isfinite(start) & np.isfinite(end)):
            raise ValueError("segment end points must be finite (3,) vectors")
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "end", end)
        object.__setattr__(self, "_delta", end - start)

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Position and velocity (3,) at time t (s) since the segment began."""
        d = self.duration
        s = min(max(t / d, 0.0), 1.0)
        if self.profile == "min_jerk":
            s2 = s * s
            shape = s2 * s * (10.0 - 15.0 * s + 6.0 * s2)
            rate = 30.0 * s2 * (1.0 - s) * (1.0 - s) / d
            return self.start + self._delta * shape, self._delta * rate
        if s < 1.0:
            return self.start + self._delta * s, self._delta / d
        return self.end.copy(), np.zeros(3)


class FootTrajectory:
    """A sequence of segments started at start_time (s); holds the last point once finished."""

    def __init__(self, segments: list[Segment], start_time: float):
        if not segments:
            raise ValueError("a foot trajectory needs at least one segment")
        self.segments = list(segments)
        self.start_time = float(start_time)
        self._ends = np.cumsum([seg.duration for seg in self.segments]).tolist()
        self._begins = [0.0, *self._ends[:-1]]

    @property
    def duration(self) -> float:
        """Total duration, s."""
        return self._ends[-1]

    def finished(self, t: float) -> bool:
        """Whether time t (s) is past the last segment."""
        return t - self.start_time >= self._ends[-1]

    def _index(self, t: float) -> int:
        return bisect.bisect_right(self._ends, t - self.start_time)

    def segment_at(self, t: float) -> Segment:
        """The segment active at time t."""
        return self.segments[min(self._index(t), len(self.segments) - 1)]

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Desired position and velocity (3,) world at time t (s)."""
        i = self._index(t)
        if i >= len(self.segments):
            return self.segments[-1].end.copy(), np.zeros(3)
        return self.segments[i].sample(t - self.start_time - self._begins[i])
