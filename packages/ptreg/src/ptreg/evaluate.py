"""Registration benchmark generated on the fly, and per-call timings."""

from __future__ import annotations

import functools
import glob
import os
import sys
import time
from dataclasses import dataclass

import numpy as np

from .geometry import apply_transform
from .metrics import rotation_error_deg, translation_error
from .registration import register, register_near
from .shapes import HELDOUT_URDF_INDICES, Shape, load_obj_shape, random_urdf_shape
from .views import RegistrationCase, make_case

SUCCESS_ROT_DEG = 10.0
SUCCESS_TRANS_M = 0.01


def benchmark_shapes(objects_dir: str | None = None) -> list[Shape]:
    """Held-out shapes: random_urdfs 900-999 (never trained on), or every .obj (metres) in objects_dir."""
    return list(_benchmark_shapes(objects_dir))


@functools.lru_cache(maxsize=4)
def _benchmark_shapes(objects_dir: str | None) -> tuple[Shape, ...]:
    if objects_dir:
        paths = sorted(glob.glob(os.path.join(objects_dir, "**", "*.obj"), recursive=True))
        if not paths:
            raise FileNotFoundError(f"no .obj meshes under {objects_dir!r}")
        return tuple(load_obj_shape(p, seed=k) for k, p in enumerate(paths))
    shapes = []
    for index in HELDOUT_URDF_INDICES:
        try:
            shapes.append(random_urdf_shape(index, seed=index))
        except ValueError:
            continue
    return tuple(shapes)


def benchmark_cases(
    n: int, seed: int, objects_dir: str | None = None, depth_noise: float = 0.0015
) -> list[RegistrationCase]:
    """n cases: a partial view at 0.3-0.6 m with depth noise vs. the full scan moved by a task transform."""
    shapes = benchmark_shapes(objects_dir)
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(shapes))
    cases = []
    for k in range(n):
        shape = shapes[order[k % len(shapes)]]
        cases.append(make_case(shape, rng, relative="task", n_source=400, n_target=1000, depth_noise=depth_noise))
    return cases


def object_frame_errors(case: RegistrationCase, estimate: np.ndarray) -> tuple[float, float]:
    """Rotation error (deg) and translation error (m) measured at the object (the source centroid)."""
    centre = case.source.mean(axis=0)
    t_est = apply_transform(estimate, centre[None])[0] - centre
    t_true = apply_transform(case.T_target_source, centre[None])[0] - centre
    return rotation_error_deg(estimate, case.T_target_source), translation_error(t_est, t_true)


@dataclass(frozen=True)
class CaseResults:
    """Per-case outcome of one method on a list of benchmark cases (each array (n,))."""

    rot_err_deg: np.ndarray
    trans_err_m: np.ndarray
    seconds: np.ndarray
    success: np.ndarray  # rotation < SUCCESS_ROT_DEG and translation < SUCCESS_TRANS_M


def evaluate_cases(method: str, cases: list[RegistrationCase], seed: int, **opts) -> CaseResults:
    """Returns one method's per-case errors and wall times; case k is registered with seed `seed + k`."""
    rot, trans, seconds = [], [], []
    for k, case in enumerate(cases):
        start = time.perf_counter()
        result = register(case.source, case.target, method, camera_position=case.camera_position, seed=seed + k,
                          **opts)
        seconds.append(time.perf_counter() - start)
        r, t = object_frame_errors(case, result.transform)
        rot.append(r)
        trans.append(t)
    rot, trans = np.asarray(rot), np.asarray(trans)
    return CaseResults(rot_err_deg=rot, trans_err_m=trans, seconds=np.asarray(seconds),
                       success=(rot < SUCCESS_ROT_DEG) & (trans < SUCCESS_TRANS_M))


def evaluate(methods: list[str], n: int, seed: int, objects_dir: str | None = None, progress: bool = False,
             **opts) -> dict:
    """Run each method on the same n cases; -> {"methods": {name: {success_rate, rot_err_deg, ...}}}."""
    cases = benchmark_cases(n, seed, objects_dir)
    table = {}
    for method in methods:
        results = evaluate_cases(method, cases, seed, **opts)
        table[method] = {
            "success_rate": float(results.success.mean()),
            "rot_err_deg": {"median": float(np.median(results.rot_err_deg)),
                            "mean": float(np.mean(results.rot_err_deg))},
            "trans_err_m": {"median": float(np.median(results.trans_err_m)),
                            "mean": float(np.mean(results.trans_err_m))},
            "ms_per_call": float(1000 * np.mean(results.seconds)),
        }
        if progress:
            print(method, table[method], file=sys.stderr, flush=True)
    return {"methods": table}


def bench(methods: list[str], n: int = 10, seed: int = 0) -> dict:
    """Median milliseconds per call of each registration method, of `register_near` on each, and of the processing
    steps."""
    from .processing import downsample_to_count, estimate_normals, hidden_point_removal, segment_objects

    cases = benchmark_cases(n, seed)
    out: dict = {"machine": "2-core CPU dev machine", "load_average_1min": os.getloadavg()[0], "n": n,
                 "methods": {}, "processing": {}}
    for method in methods:
        register(cases[0].source, cases[0].target, method, camera_position=cases[0].camera_position)  # warm-up
        times, cpu = [], []
        for case in cases:
            start, start_cpu = time.perf_counter(), time.process_time()
            register(case.source, case.target, method, camera_position=case.camera_position, seed=seed)
            times.append(time.perf_counter() - start)
            cpu.append(time.process_time() - start_cpu)
        # CPU time is reported beside wall time because the shared machine's load inflates wall time;
        # for single-threaded work (RPM-Net runs on one torch thread) it approximates an idle-machine
        # wall time, for Open3D's multi-threaded parts it sums over threads.
        out["methods"][method] = {
            "ms_per_call": 1000 * float(np.median(times)),
            "ms_mean": 1000 * float(np.mean(times)),
            "cpu_ms_per_call": 1000 * float(np.median(cpu)),
        }

    def timed(fn):
        times = []
        for case in cases:
            start = time.perf_counter()
            fn(case)
            times.append(time.perf_counter() - start)
        return 1000 * float(np.median(times))

    # The tracking form on each method, near two priors (the truth and the identity), as legmanip's tracker calls it
    out["register_near"] = {
        method: {"ms_per_call": timed(lambda c, m=method: register_near(
            c.source, c.target, np.stack([c.T_target_source, np.eye(4)]), m, camera_position=c.camera_position,
            seed=seed))}
        for method in methods
    }

    rng = np.random.default_rng(seed)
    ground = np.column_stack(
        [rng.uniform(-0.3, 0.3, 3000), rng.uniform(-0.3, 0.3, 3000), rng.normal(0, 0.001, 3000)]
    )
    # A camera's ground plane (legmanip's background cloud is ~70 000 points): the bucketed FPS path
    plane = np.column_stack(
        [rng.uniform(0.2, 0.9, 70000), rng.uniform(-0.35, 0.35, 70000), rng.normal(-0.3, 0.001, 70000)]
    )
    out["processing"] = {
        "estimate_normals_400_ms": timed(lambda c: estimate_normals(c.source, c.camera_position, radius=0.01)),
        "downsample_to_count_fps_1000_to_400_ms": timed(lambda c: downsample_to_count(c.target, 400)),
        "downsample_to_count_fps_70000_plane_to_400_ms": timed(lambda c: downsample_to_count(plane, 400)),
        "hidden_point_removal_1000_ms": timed(lambda c: hidden_point_removal(c.target, c.camera_position)),
        "segment_objects_3400_ms": timed(
            lambda c: segment_objects(np.vstack([ground, c.source - c.source.min(0) * [0, 0, 1] + [0, 0, 0.004]]))
        ),
    }
    return out
