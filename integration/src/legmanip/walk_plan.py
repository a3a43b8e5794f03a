"""Where a walk closer goes: the stand pose that puts the object at the task's nominal place ahead of a front foot,
and the heading the robot takes there.

A walk that keeps the heading leaves a goal behind the object (an object pushed past it, out of reach) behind it
for the policy: a pull, which the policies do badly, and whose foot's way in shoves the object further. A walk that
faces the goal puts the goal ahead of the object, as at every episode's start.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from legctl.state import wrap_angle
from legmanip.geometry import stand_pose_for

WALK_HEADINGS = ("goal", "keep")
MIN_WAY_M = 0.03  # a goal nearer the object than this gives no heading: keep the robot's
MAX_DIRECT_TURN_RAD = math.radians(45.0)  # a larger turn goes round the object first
CIRCLE_MIN_M = 0.5  # base-to-object distance going round (m): the trunk's half length, the feet and the object
ARC_RAD = math.radians(40.0)  # the largest arc of one waypoint going round


@dataclass(frozen=True)
class WalkPlan:
    """A walk closer: `waypoints` (x, y, yaw; world frame, m, rad) in order, the last the stand pose; `heading`
    how its heading was chosen: "kept" (the robot's), "direct" (the goal's, reached on the way) or "round" (the
    goal's, going round the object first, facing it)."""

    waypoints: tuple[tuple[float, float, float], ...]
    heading: str


def goal_facing_walk(object_xy: np.ndarray, goal_xy: np.ndarray, base_xy: np.ndarray, base_yaw: float,
                     places: list[tuple[float, float]]) -> WalkPlan:
    """Plans a walk that ends heading along the object's way to its goal.

    Args:
        object_xy: (2,) the object's position, world frame (m), as the pose source last saw it.
        goal_xy: (2,) the goal's position, world frame (m).
        base_xy: (2,) the robot base's position now, world frame (m).
        base_yaw: the robot's heading now (rad).
        places: the object's places in the base frame (x, y; m) a stand pose may put it at, one per leg that may
            push (ahead of FL: y > 0; FR: y < 0); the nearest stand pose of those is taken.

    Returns the plan: a goal within MIN_WAY_M of the object keeps the heading (kept_heading_stand); a turn up to
    MAX_DIRECT_TURN_RAD goes straight to the stand pose; a larger one first goes round the object on a circle (its
    distance now, at least CIRCLE_MIN_M) facing it, in arcs up to ARC_RAD, to the side of it away from the goal,
    then walks in.
    """
    object_xy, goal_xy, base_xy = (np.asarray(v, dtype=float)[:2] for v in (object_xy, goal_xy, base_xy))
    if not places:
        raise ValueError("goal_facing_walk needs at least one place for the object")
    if not all(np.isfinite(v).all() for v in (object_xy, goal_xy, base_xy)) or not np.isfinite(base_yaw):
        raise ValueError("goal_facing_walk needs finite positions and heading")

    def nearest_stand(yaw: float) -> tuple[float, float, float]:
        return min((stand_pose_for(object_xy, yaw, p) for p in places),
                   key=lambda t: math.hypot(t[0] - base_xy[0], t[1] - base_xy[1]))

    way = goal_xy - object_xy
    if np.linalg.norm(way) < MIN_WAY_M:
        return WalkPlan((kept_heading_stand(object_xy, base_xy, base_yaw, places),), "kept")
    yaw = math.atan2(way[1], way[0])
    stand = nearest_stand(yaw)
    if abs(wrap_angle(yaw - base_yaw)) <= MAX_DIRECT_TURN_RAD:
        return WalkPlan((stand,), "direct")

    # Round the object: the base's bearing from it goes, the shorter way, to the one behind it from the goal
    offset = base_xy - object_xy
    radius = max(float(np.linalg.norm(offset)), CIRCLE_MIN_M)
    bearing_now = math.atan2(offset[1], offset[0])
    sweep = wrap_angle(yaw + math.pi - bearing_now)
    n_arcs = max(1, math.ceil(abs(sweep) / ARC_RAD))
    waypoints = []
    for k in range(1, n_arcs + 1):
        bearing = bearing_now + sweep * k / n_arcs
        waypoints.append((float(object_xy[0] + radius * math.cos(bearing)),
                          float(object_xy[1] + radius * math.sin(bearing)), float(wrap_angle(bearing + math.pi))))
    return WalkPlan((*waypoints, stand), "round")


def kept_heading_stand(object_xy: np.ndarray, base_xy: np.ndarray, base_yaw: float,
                       places: list[tuple[float, float]]) -> tuple[float, float, float]:
    """Returns the stand pose (x, y, yaw; world, m, rad) of a walk that keeps the heading `base_yaw` (rad): the
    object (2,) at the place (base frame, m) on its side of the trunk's axis now, else at the first of `places`.
    `object_xy`, `base_xy`: (2,) world frame (m)."""
    if not places:
        raise ValueError("kept_heading_stand needs at least one place for the object")
    offset = np.asarray(object_xy, dtype=float)[:2] - np.asarray(base_xy, dtype=float)[:2]
    lateral = -math.sin(base_yaw) * offset[0] + math.cos(base_yaw) * offset[1]  # y in the base frame
    same_side = [p for p in places if (p[1] < 0.0) == (lateral < 0.0)]
    return stand_pose_for(object_xy, base_yaw, (same_side or places)[0])
