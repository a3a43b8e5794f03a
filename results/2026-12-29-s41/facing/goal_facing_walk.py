"""Screen: walks closer that turn to face the goal. `legmanip eval` as it is, with LegManipEnv.walk_closer
replaced: the robot ends heading along the object's way to its goal (goal minus object, world xy, where the pose
source last saw the object), with the object at the task's nominal place ahead of a front foot (the side whose stand
pose is nearer), so that the goal lies ahead of the object as in every episode's start. Where the heading must turn
by more than MAX_DIRECT_TURN, the robot first goes round the object on a circle (radius: its distance now, at least
CIRCLE_MIN_M), facing it, in arcs of at most ARC_RAD, then walks in. Where the goal is within MIN_WAY_M of the
object, the heading is kept (the walk as in legmanip 0.1.41).

    python results/2026-12-29-s41/facing/goal_facing_walk.py --task box-flip-push --method ours --seed 11 \
        --episodes 40 --json --out F.json
"""
import json
import math
import os
import sys

import numpy as np

from legmanip import env as env_module
from legmanip import evaluate
from legmanip.geometry import invert, stand_pose_for, yaw_of
from legmanip.perception import PerceptionError
from legctl.state import wrap_angle

MIN_WAY_M = float(os.environ.get("FACING_MIN_WAY_M", "0.03"))
MAX_DIRECT_TURN = math.radians(float(os.environ.get("FACING_MAX_DIRECT_TURN_DEG", "45")))
CIRCLE_MIN_M = float(os.environ.get("FACING_CIRCLE_MIN_M", "0.5"))
ARC_RAD = math.radians(float(os.environ.get("FACING_ARC_DEG", "40")))
LOG = os.environ.get("FACING_LOG", "1") == "1"


def facing_targets(object_xy, goal_xy, base_xy, base_yaw, nominal) -> tuple[list[tuple[float, float, float]], str]:
    """Returns the walk's waypoints (x, y, yaw; world, m, rad), the last the stand pose, and how it was chosen."""
    way = np.asarray(goal_xy) - np.asarray(object_xy)
    if np.linalg.norm(way) < MIN_WAY_M:
        return [stand_pose_for(object_xy, base_yaw, nominal)], "kept"
    yaw = math.atan2(way[1], way[0])
    mirrored = (nominal[0], -nominal[1])
    # The side whose stand pose is nearer the robot now
    stand = min((stand_pose_for(object_xy, yaw, p) for p in (nominal, mirrored)),
                key=lambda t: np.hypot(t[0] - base_xy[0], t[1] - base_xy[1]))
    turn = wrap_angle(yaw - base_yaw)
    if abs(turn) <= MAX_DIRECT_TURN:
        return [stand], "direct"
    # Round the object, facing it: the base's bearing from the object goes from its bearing now to the one behind
    # the object on its way to the goal (bearing yaw + pi), the shorter way round.
    offset = np.asarray(base_xy) - np.asarray(object_xy)
    radius = max(float(np.linalg.norm(offset)), CIRCLE_MIN_M)
    bearing_now = math.atan2(offset[1], offset[0])
    sweep = wrap_angle(yaw + math.pi - bearing_now)
    n_arcs = max(1, math.ceil(abs(sweep) / ARC_RAD))
    waypoints = []
    for k in range(1, n_arcs + 1):
        bearing = bearing_now + sweep * k / n_arcs
        x, y = object_xy[0] + radius * math.cos(bearing), object_xy[1] + radius * math.sin(bearing)
        waypoints.append((float(x), float(y), float(wrap_angle(bearing + math.pi))))
    return waypoints + [stand], "round"


def goal_facing_walk_closer(self) -> dict:
    self._require_episode()
    if self.config.fidelity != "full":
        raise ValueError(f"walk_closer needs the full-fidelity robot; this env is {self.config.fidelity!r}")
    base, estimate = self.scene.base_pose(), self.object_pose_estimate()
    local = (invert(base) @ estimate)[:2, 3]
    nominal = np.array(self.task.object_xy, dtype=float)
    targets, how = facing_targets(estimate[:2, 3], self.scene.goal_pose[:2, 3], base[:2, 3], yaw_of(base[:3, :3]),
                                  tuple(nominal))
    if how == "kept" and "FR" in self.config.legs and ("FL" not in self.config.legs or local[1] < 0.0):
        nominal[1] = -nominal[1]
        targets = [stand_pose_for(estimate[:2, 3], yaw_of(base[:3, :3]), nominal)]
    self.frames = []
    frames = self.frames if self.render_mode else None
    for i, target in enumerate(targets):
        last = i == len(targets) - 1
        walk = env_module.walk_to(self.scene, target, env_module.WALK_SETTLE_S if last else 0.0, frames=frames)
        if walk["fell"]:
            break
    self._walks += 1
    walk |= {"object_base_before": np.round(local, 4).tolist(), "lost_sight": False, "facing": how,
             "waypoints": len(targets)}
    if not walk["fell"]:
        try:
            self._observation = self._observe()
        except PerceptionError:
            walk["lost_sight"] = True
    if LOG:
        after = (invert(self.scene.base_pose()) @ self.scene.object_pose())[:2, 3]
        goal_after = (invert(self.scene.base_pose()) @ self.scene.goal_pose)[:2, 3]
        print("WALK " + json.dumps({"facing": how, "waypoints": len(targets), "event": walk["event"],
                                    "object_base_before": walk["object_base_before"],
                                    "object_base_after": np.round(after, 3).tolist(),
                                    "goal_base_after": np.round(goal_after, 3).tolist(),
                                    "sim_time_s": walk["sim_time_s"]}), file=sys.stderr)
    return walk


env_module.LegManipEnv.walk_closer = goal_facing_walk_closer
sys.exit(evaluate.main(sys.argv[1:]))
