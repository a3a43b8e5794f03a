"""Probe: the tracker told which way the commanded push should turn the object.

Usage: [LEVER=0.01] [MIN_YAW=10] python torque_probe.py eval ... --pose-source tracking ...
After each step the env's commanded contact point c and push m (base frame, at the frame before the step) give the
yaw the push should cause: the sign of ((c - centroid) x m)_z, if the lever |(c - centroid)_xy x m_xy| / |m_xy|
exceeds LEVER (m). At the next frame, of the tracker's fitting candidates, those whose object yaw since the last
estimate has the other sign and exceeds MIN_YAW (deg) are dropped (unless none is left), then the least turn from
a prior wins, as ptreg.register_near ranks them. Flips (pushes with |m_z| > |m_xy|) are left alone.
"""

import os
import sys

import numpy as np

from legmanip import env as env_module
from legmanip import perception
from legmanip.geometry import invert

LEVER = float(os.environ.get("LEVER", "0.01"))
MIN_YAW = float(os.environ.get("MIN_YAW", "10"))
_step = env_module.LegManipEnv.step
_track = perception.TrackingPose.relative_goal_base


def step(self, action):
    decoded = env_module.pc_spaces.decode_action(action, self.config.legs, self.config.perception.n_object)
    contact = decoded.contact_point(self._observation).astype(np.float64)
    push = np.asarray(decoded.motion, dtype=np.float64)
    centroid = self._observation.object_points.astype(np.float64).mean(axis=0)
    base = self.scene.base_pose()
    lever, horizontal = (contact - centroid)[:2], push[:2]
    torque = lever[0] * horizontal[1] - lever[1] * horizontal[0]
    flip = abs(push[2]) > np.linalg.norm(horizontal)
    if not flip and np.linalg.norm(horizontal) > 0 and abs(torque) / np.linalg.norm(horizontal) > LEVER:
        world_z = base[:3, :3] @ np.array([0.0, 0.0, 1.0])  # the base's z in the world (yaw about it)
        self.pose_source._expected_turn = (np.sign(torque), world_z)
    else:
        self.pose_source._expected_turn = None
    return _step(self, action)


def yaw_deg(rotation, axis):
    """Signed angle (deg) of a rotation's axis-angle vector along `axis`."""
    angle = np.arccos(np.clip((np.trace(rotation) - 1) / 2, -1.0, 1.0))
    if angle < 1e-9:
        return 0.0
    vector = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0],
                       rotation[1, 0] - rotation[0, 1]]) / (2 * np.sin(angle)) * angle
    return float(np.degrees(vector @ axis))


def relative_goal_base(self, scene, observed_points_base=None):
    before_world = self._relative_world
    estimate = _track(self, scene, observed_points_base)
    expected = getattr(self, "_expected_turn", None)
    self._expected_turn = None
    result = self.last_result
    if result is None or expected is None:
        return estimate
    sign, axis = expected
    base = scene.base_pose()
    fitting = [h for h in result.hypotheses if np.isfinite(h.score)]
    # The object's rotation since the last estimate: P_k P_{k-1}^-1 = T_k^-1 T_{k-1} (world frame)
    agreeing = [h for h in fitting
                if not (np.sign(yaw := yaw_deg((invert(base @ h.transform @ invert(base)) @ before_world)[:3, :3],
                                               axis)) == -sign and abs(yaw) > MIN_YAW)]
    pool = agreeing or fitting
    chosen = min(pool, key=lambda h: (h.score, h.chamfer))
    self._relative_world = base @ chosen.transform @ invert(base)
    return chosen.transform


env_module.LegManipEnv.step = step
perception.TrackingPose.relative_goal_base = relative_goal_base

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
