"""Timing: pcpolicy.goal_tilt_deg (0.1.8, through the torch batch) against the 0.1.7 numpy version (copied below),
one 400-point cloud, 2000 calls each, alternating blocks of 200; and PlanningPolicy.act (0.1.8) on the same cloud.

    OMP_NUM_THREADS=1 python results/2026-12-21-s22/tilt-timing/time_tilt.py
"""
import json
import time

import numpy as np
import torch

import pcpolicy


def kabsch_numpy(source, target):  # pcpolicy 0.1.7's _kabsch_rotation
    a, b = source - source.mean(axis=0), target - target.mean(axis=0)
    u, _, vt = np.linalg.svd(a.T @ b)
    d = np.sign(np.linalg.det(vt.T @ u.T))
    return vt.T @ np.diag([1.0, 1.0, d]) @ u.T


def tilt_numpy(points, flow):  # pcpolicy 0.1.7's goal_tilt_deg, checks included
    points, flow = np.asarray(points, dtype=np.float64), np.asarray(flow, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3 or flow.shape != points.shape or len(points) < 3:
        raise ValueError("shape")
    if not (np.all(np.isfinite(points)) and np.all(np.isfinite(flow))):
        raise ValueError("finite")
    return float(np.degrees(np.arccos(np.clip(kabsch_numpy(points, points + flow)[2, 2], -1.0, 1.0))))


torch.set_num_threads(1)
rng = np.random.default_rng(0)
points = (rng.uniform(-0.04, 0.04, (400, 3)) + [0.35, 0.0, -0.25]).astype(np.float32)
angle = np.radians(90.0)
rotation = np.array([[1, 0, 0], [0, np.cos(angle), -np.sin(angle)], [0, np.sin(angle), np.cos(angle)]])
flow = ((points - points.mean(0)) @ rotation.T + points.mean(0) + [0.15, 0.0, 0.0] - points).astype(np.float32)
assert abs(tilt_numpy(points, flow) - pcpolicy.goal_tilt_deg(points, flow)) < 1e-6
times = {"numpy_0.1.7_us": [], "torch_0.1.8_us": []}
for _ in range(10):
    for name, fn in (("numpy_0.1.7_us", tilt_numpy), ("torch_0.1.8_us", pcpolicy.goal_tilt_deg)):
        start = time.perf_counter()
        for _ in range(200):
            fn(points, flow)
        times[name].append((time.perf_counter() - start) / 200 * 1e6)
planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"))
obs = pcpolicy.Observation(object_points=points, background_points=np.zeros((400, 3), np.float32), goal_flow=flow)
start = time.perf_counter()
for _ in range(500):
    planner.act(obs)
act_us = (time.perf_counter() - start) / 500 * 1e6
print(json.dumps({k: round(float(np.median(v)), 1) for k, v in times.items()} | {"planning_act_us": round(act_us, 1),
                  "blocks": {k: [round(x, 1) for x in v] for k, v in times.items()}}))
