"""legmanip.walk_plan: the heading and waypoints of a walk closer, on plain arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest

from legctl.state import wrap_angle
from legmanip.geometry import planar_transform
from legmanip.walk_plan import ARC_RAD, CIRCLE_MIN_M, MIN_WAY_M, goal_facing_walk, kept_heading_stand

PLACES = [(0.30, 0.11), (0.30, -0.11)]  # ahead of FL, ahead of FR (base frame, m)


def object_in_base(stand, object_xy):
    """The object's xy in the base frame of a stand pose (x, y, yaw)."""
    local = np.linalg.inv(planar_transform(*stand)) @ np.array([object_xy[0], object_xy[1], 0.0, 1.0])
    return local[:2]


def test_a_goal_ahead_gives_a_direct_walk_heading_along_the_objects_way():
    object_xy, goal_xy = np.array([0.5, 0.05]), np.array([0.65, 0.12])
    plan = goal_facing_walk(object_xy, goal_xy, np.zeros(2), 0.0, PLACES)
    assert plan.heading == "direct" and len(plan.waypoints) == 1
    stand = plan.waypoints[-1]
    assert stand[2] == pytest.approx(math.atan2(0.07, 0.15))
    local = object_in_base(stand, object_xy)
    assert any(np.allclose(local, p, atol=1e-9) for p in PLACES)
    goal_local = object_in_base(stand, goal_xy)
    assert goal_local[0] - local[0] == pytest.approx(np.hypot(0.15, 0.07)) and goal_local[1] == pytest.approx(local[1])


def test_a_goal_behind_the_object_goes_round_it_facing_it_to_the_far_side():
    object_xy, goal_xy, base_xy = np.array([0.55, 0.0]), np.array([0.40, 0.02]), np.zeros(2)
    plan = goal_facing_walk(object_xy, goal_xy, base_xy, 0.0, PLACES)
    assert plan.heading == "round"
    *round_points, stand = plan.waypoints
    way_yaw = math.atan2(goal_xy[1] - object_xy[1], goal_xy[0] - object_xy[0])
    bearings = [math.atan2(y - object_xy[1], x - object_xy[0]) for x, y, _ in round_points]
    for (x, y, yaw), bearing in zip(round_points, bearings, strict=True):
        # at the distance the robot stands at now (0.55 m), the minimum or more
        assert np.hypot(x - object_xy[0], y - object_xy[1]) == pytest.approx(max(0.55, CIRCLE_MIN_M))
        assert wrap_angle(yaw - (bearing + math.pi)) == pytest.approx(0.0, abs=1e-9)  # facing the object
    steps = np.diff(np.unwrap([math.atan2(-object_xy[1], -object_xy[0]), *bearings]))
    assert np.all(np.abs(steps) <= ARC_RAD + 1e-9) and (np.all(steps > 0) or np.all(steps < 0))  # one way round
    assert wrap_angle(bearings[-1] - (way_yaw + math.pi)) == pytest.approx(0.0, abs=1e-9)  # behind it from the goal
    assert stand[2] == pytest.approx(way_yaw)
    local, goal_local = object_in_base(stand, object_xy), object_in_base(stand, goal_xy)
    assert any(np.allclose(local, p, atol=1e-9) for p in PLACES) and goal_local[0] > local[0]


def test_a_goal_at_the_object_keeps_the_heading_and_the_objects_side():
    object_xy = np.array([0.5, -0.2])  # right of the trunk's axis
    plan = goal_facing_walk(object_xy, object_xy + [MIN_WAY_M / 2, 0.0], np.zeros(2), 0.3, PLACES)
    assert plan.heading == "kept" and plan.waypoints == (kept_heading_stand(object_xy, np.zeros(2), 0.3, PLACES),)
    stand = plan.waypoints[0]
    assert stand[2] == 0.3 and np.allclose(object_in_base(stand, object_xy), PLACES[1])  # ahead of FR
    # with FL alone the object goes ahead of FL whatever its side
    assert np.allclose(object_in_base(kept_heading_stand(object_xy, np.zeros(2), 0.3, PLACES[:1]), object_xy),
                       PLACES[0])


def test_one_place_is_always_the_one_taken():
    object_xy, goal_xy = np.array([0.55, 0.0]), np.array([0.40, 0.0])
    stand = goal_facing_walk(object_xy, goal_xy, np.zeros(2), 0.0, PLACES[1:]).waypoints[-1]
    assert np.allclose(object_in_base(stand, object_xy), PLACES[1])


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="at least one place"):
        goal_facing_walk(np.zeros(2), np.ones(2), np.zeros(2), 0.0, [])
    with pytest.raises(ValueError, match="finite"):
        goal_facing_walk(np.array([np.nan, 0.0]), np.ones(2), np.zeros(2), 0.0, PLACES)
    with pytest.raises(ValueError, match="at least one place"):
        kept_heading_stand(np.zeros(2), np.zeros(2), 0.0, [])
