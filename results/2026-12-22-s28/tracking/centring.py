"""Offline: on the frames dump_frames.py saved (DIR), ICP from the goal's rotation with the plain centroids against
the centroid of the scan's camera-visible part, on the frames whose box has turned to within 20 degrees of its goal.

Usage: python centring.py DIR
"""

import glob
import re
import sys

import numpy as np

import ptreg
from ptreg.metrics import mean_flow_error
from ptreg.processing import hidden_point_removal
from ptreg.registration import _icp, _Problem


def visible_centred(source, target, camera, rounds=2):
    start = np.eye(4)
    start[:3, 3] = target.mean(axis=0) - source.mean(axis=0)
    for _ in range(rounds):
        inverse = np.linalg.inv(start)
        visible = hidden_point_removal(target @ inverse[:3, :3].T + inverse[:3, 3], camera)
        start[:3, 3] = target[visible].mean(axis=0) - source.mean(axis=0)
    return start


frames = plain_ok = visible_ok = 0
for path in sorted(glob.glob(sys.argv[1] + "/*.npz")):
    if int(re.findall(r"frame_(\d+)", path)[0]) == 0:  # the first frame is not registered
        continue
    d = np.load(path)
    source, target, truth, camera = d["source"], d["target"], d["truth"], d["camera"]
    if ptreg.rotation_error_deg(truth, np.eye(4)) >= 20.0:
        continue
    radius = float(np.max(np.linalg.norm(target - target.mean(axis=0), axis=1)))
    problem = _Problem(source=source, target=target, source_normals=None, target_normals=None,
                       camera_position=np.zeros(3), radius=radius, estimate_missing=False)
    plain = _icp(problem, source, visible_centred(source, target, camera, rounds=0), estimation="point_to_point")
    visible = _icp(problem, source, visible_centred(source, target, camera), estimation="point_to_point")
    frames += 1
    plain_ok += mean_flow_error(source, plain, truth) < 0.01
    visible_ok += mean_flow_error(source, visible, truth) < 0.01
print(f"{frames} frames with the box within 20 deg of its goal's rotation: ICP from the goal's rotation within 1 cm"
      f" in {plain_ok} (plain centroids) and {visible_ok} (the scan's visible part)")
