"""`register(source, target, method=...)`: one entry point for every registration method.

Methods (T_target_source maps the partial source view onto the full target scan, both (N, 3) metres in
one frame, e.g. the robot base frame):
  icp     Open3D ICP, point-to-point (default) or point-to-plane (estimation="point_to_plane"), started
          from the centroid-aligning translation (or `init`).
  fpfh    FPFH features + RANSAC on feature matches (Open3D), then point-to-plane ICP.
  kiss    KISS-ICP's voxel hash map of the target and its robust point-to-point registration, with the
          voxel size scaled to the object (10% of its radius: 5 mm for a 10 cm object; its default
          of 1 m is for LiDAR scenes).
  rpmnet  RPM-Net (trained here, shipped checkpoint).
  multi-<m>  The paper's inference trick for any m: register rotated copies of the source (rotations
          about its centroid, set "random6" (paper) or "cube24"), rank the candidates by flow distance
          and by Chamfer distance, take the lowest rank sum with `chamfer_weight` on Chamfer (default:
          the number of hypotheses, so Chamfer decides and flow breaks ties), and undo the known
          rotation. multi-rpmnet runs all copies as one batch with shared target features.
  <m>+icp  Any of the above followed by point-to-plane ICP refinement (for multi: every candidate is
          refined before ranking).

`register_near(source, target, priors, method=...)` is the tracking form: the same candidates plus ICP started
at each expected transform, and, among the candidates that fit, the one that turns least from one of them.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree

from ._checks import as_normals, as_points, as_rotation, as_transform, as_vector3
from ._rpm_input import normal_radius, prepare_inputs
from .geometry import apply_transform, make_transform, rotation_about_point, rotation_set
from .metrics import rotation_error_deg
from .processing import estimate_normals, hidden_point_removal, voxel_downsample

BASE_METHODS = ("icp", "fpfh", "kiss", "rpmnet")


@dataclass(frozen=True, kw_only=True)
class Hypothesis:
    """One candidate: its start rotation index, T_target_source (4, 4), flow (m), Chamfer (m), rank score.

    In `register_near`'s results the score is the turn (deg) from the nearest prior, inf where the candidate does
    not fit; index -1 - k marks the candidate started at prior k, -1 - K - k (K priors) the one started at prior
    k's rotation with the source's centroid moved onto that of the target's camera-visible part, and -1 - 2K - m
    the one started, recentred so, at the m-th of `start_rotations`.
    """

    index: int
    transform: np.ndarray
    flow: float
    chamfer: float
    score: float


@dataclass(frozen=True, kw_only=True)
class RegistrationResult:
    """A registration: transform (4, 4) T_target_source, fitness (inlier fraction of the source),
    inlier_rmse (m), method name, wall seconds, and the hypotheses tried (the chosen one is `chosen`)."""

    transform: np.ndarray
    fitness: float
    inlier_rmse: float
    method: str
    seconds: float
    hypotheses: tuple[Hypothesis, ...]
    chosen: int = 0


def available_methods() -> tuple[str, ...]:
    """Names `register` accepts (each also with a '+icp' suffix)."""
    return BASE_METHODS + tuple(f"multi-{m}" for m in BASE_METHODS)


def _parse_method(method: str) -> tuple[str, bool, bool]:
    if not isinstance(method, str):
        raise TypeError(f"method must be a string, got {type(method).__name__}")
    name, refine = method, False
    if name.endswith("+icp"):
        name, refine = name[: -len("+icp")], True
    multi = name.startswith("multi-")
    base = name[len("multi-") :] if multi else name
    if base not in BASE_METHODS:
        raise ValueError(f"unknown registration method {method!r}; available: {', '.join(available_methods())} "
                         "(optionally with '+icp')")
    return base, multi, refine


@dataclass
class _Problem:
    """Validated inputs plus lazily estimated normals, shared by the candidates of one call."""

    source: np.ndarray
    target: np.ndarray
    source_normals: np.ndarray | None
    target_normals: np.ndarray | None
    camera_position: np.ndarray
    radius: float
    estimate_missing: bool
    _tree: cKDTree | None = None

    def target_normals_or_estimate(self, why: str) -> np.ndarray:
        if self.target_normals is None:
            if not self.estimate_missing:
                raise ValueError(f"{why} needs target_normals (estimate_missing_normals=False)")
            self.target_normals = estimate_normals(self.target, camera_position=None, radius=normal_radius(self.target))
        return self.target_normals

    def source_normals_or_estimate(self, why: str) -> np.ndarray:
        if self.source_normals is None:
            if not self.estimate_missing:
                raise ValueError(f"{why} needs source_normals (estimate_missing_normals=False)")
            self.source_normals = estimate_normals(self.source, camera_position=self.camera_position,
                                                   radius=normal_radius(self.target))
        return self.source_normals

    @property
    def tree(self) -> cKDTree:
        if self._tree is None:
            self._tree = cKDTree(self.target)
        return self._tree


def register(
    source,
    target,
    method: str = "icp",
    *,
    source_normals=None,
    target_normals=None,
    seed: int = 0,
    **opts,
) -> RegistrationResult:
    """Register a partial `source` (N, 3) onto a full `target` (M, 3) scan; return T_target_source.

    source_normals / target_normals: optional (N, 3) / (M, 3) unit normals (source: facing the camera,
      target: outward). Missing ones are estimated with Open3D where a method needs them.
    seed: seeds every random choice (RANSAC, sampling, random rotation sets).
    opts: camera_position (3,) where the source was seen from (default: the frame origin, i.e. a
      camera or robot-base frame); init (4, 4) initial guess for icp/kiss (default: align centroids);
      estimation "point_to_point" | "point_to_plane" (icp); rotations "cube24" | "random6" and
      chamfer_weight (multi-); n_iters (rpmnet, default 5); checkpoint path (rpmnet); torch_threads
      (rpmnet, default 1); coarse_iters (multi-rpmnet: iterations run on every start before the 4
      best continue, default 1); refine_top (+icp on multi-: how many lowest-Chamfer candidates to refine, 8);
      inlier_threshold m for fitness (default 10% of the target radius); estimate_missing_normals
      (default True; False raises when normals are needed but missing).
    """
    start = time.perf_counter()
    base, multi, refine = _parse_method(method)
    source = as_points(source, "source")
    target = as_points(target, "target")
    if source_normals is not None:
        source_normals = as_normals(source_normals, len(source), "source_normals")
    if target_normals is not None:
        target_normals = as_normals(target_normals, len(target), "target_normals")
    camera = opts.pop("camera_position", None)
    camera = np.zeros(3) if camera is None else as_vector3(camera, "camera_position")
    radius = float(np.max(np.linalg.norm(target - target.mean(axis=0), axis=1)))
    if radius <= 0:
        raise ValueError("target has zero extent (all points coincide)")
    problem = _Problem(source=source, target=target, source_normals=source_normals, target_normals=target_normals,
                       camera_position=camera, radius=radius,
                       estimate_missing=bool(opts.pop("estimate_missing_normals", True)))
    inlier_threshold = float(opts.pop("inlier_threshold", 0.1 * radius))
    rotations_name = opts.pop("rotations", "cube24")
    chamfer_weight = opts.pop("chamfer_weight", None)
    init = opts.pop("init", None)
    init = None if init is None else as_transform(init, "init")
    n_iters = int(opts.pop("n_iters", 5))
    torch_threads = int(opts.pop("torch_threads", 1))
    refine_top = int(opts.pop("refine_top", 8))
    coarse_iters = int(opts.pop("coarse_iters", 1))
    checkpoint = opts.pop("checkpoint", None)
    estimation = opts.pop("estimation", "point_to_point")
    if estimation not in ("point_to_point", "point_to_plane"):
        raise ValueError(f"estimation must be 'point_to_point' or 'point_to_plane', got {estimation!r}")
    if opts:
        raise TypeError(f"unknown register options: {', '.join(sorted(opts))}")

    if multi:
        starts = rotation_set(rotations_name, seed=seed)
    else:
        starts = np.eye(3)[None]
    centre = source.mean(axis=0)
    if base == "rpmnet":
        candidates = _rpmnet(problem, starts, n_iters=n_iters, checkpoint=checkpoint, seed=seed, threads=torch_threads,
                             coarse_iters=coarse_iters)
    else:
        candidates = []
        for rotation in starts:
            pre = rotation_about_point(rotation, centre)
            guess = init if (init is not None and not multi) else _centroid_guess(apply_transform(pre, source), target)
            moved = apply_transform(pre, source)
            if base == "icp":
                found = _icp(problem, moved, guess, estimation=estimation)
            elif base == "fpfh":
                found = _fpfh(problem, moved, seed=seed)
            else:
                found = _kiss(problem, moved, guess)
            candidates.append(found @ pre)  # undo the known rotation
    if refine:
        # Refine only the most promising candidates (lowest one-sided Chamfer): ICP on all 24 would
        # dominate the cost, and a badly wrong start does not become right by local refinement.
        chamfers = [_one_sided_chamfer(problem, c) for c in candidates]
        for i in np.argsort(chamfers)[:refine_top]:
            candidates[i] = _icp(problem, source, candidates[i], estimation="point_to_plane", distance=0.1 * radius)
    # Default weight = number of hypotheses: one Chamfer rank outweighs any flow-rank gap, so flow only
    # breaks ties. Measured: a weight of 4 lost 13 points of success on the task distribution, whose
    # goals are large rotations that flow distance (which favours small motions) ranks low.
    weight = float(len(candidates) if chamfer_weight is None else chamfer_weight)
    hypotheses, chosen = _rank(problem, candidates, weight)
    transform = hypotheses[chosen].transform
    fitness, rmse = _fitness(problem, transform, inlier_threshold)
    return RegistrationResult(
        transform=transform, fitness=fitness, inlier_rmse=rmse, method=method,
        seconds=time.perf_counter() - start, hypotheses=tuple(hypotheses), chosen=chosen,
    )


def register_near(
    source,
    target,
    priors,
    method: str = "multi-rpmnet+icp",
    *,
    fit_tolerance: float = 0.1,
    prior_penalty_deg=None,
    recentre=True,
    start_rotations=None,
    seed: int = 0,
    **opts,
) -> RegistrationResult:
    """Register a partial `source` (N, 3) onto a full `target` (M, 3) near expected values of T_target_source.

    The tracking form of `register`, for a pose that moves little between calls or ends where it was sent.
    The candidates are `register(source, target, method, seed=seed, **opts)`'s hypotheses plus point-to-point ICP
    started at each prior, and at each prior's rotation with the source's centroid on that of the target's
    camera-visible part (`recentre`): a prior's rotation can be right while its translation is not (the goal, for an
    object that has turned but not yet arrived), and ICP from a pose many centimetres off settles on a wrong fit. Of
    those whose one-sided Chamfer (source -> target) is within (1 + fit_tolerance) times the least, the one whose
    rotation differs least from one of the priors' wins (ties by Chamfer); a Hypothesis's `score` is that turn (deg,
    plus the prior's penalty; inf if it does not fit). A symmetric object's symmetric poses fit equally well, and
    one view cannot tell them apart (flow and Chamfer ranks then pick one of them by chance); a prior keeps the
    branch it is on, so a tracker started from a known pose stays on it while the object turns by less than half its
    symmetry angle between calls, or ends near another prior (e.g. the goal, for a commanded flip).

    Args:
      source: (N, 3) observed points (m), e.g. the robot base frame.
      target: (M, 3) the full scan, in the same frame.
      priors: (4, 4) or (K, 4, 4) expected T_target_source, e.g. a tracker's last estimate and the identity
        (the source already at the target's pose).
      method: any `register` method (see `available_methods`).
      fit_tolerance: relative Chamfer margin (>= 0) within which candidates count as fitting.
      prior_penalty_deg: optional (K,) degrees (>= 0) added to a candidate's turn from each prior: a prior the
        caller trusts less, e.g. the last estimate when the object was just pushed to flip over.
      recentre: True, False, or (K,) bools: which priors also start a candidate at their rotation with the
        centroids aligned (index -1 - K - k; the target's part visible from `camera_position` in opts, default
        the frame origin). One whose translation is right anyway gains little from it and adds a candidate that
        fits nearly as well with no turn at all.
      start_rotations: optional (M, 3, 3) more rotations of T_target_source to start ICP at, each recentred as
        above, e.g. the last estimate turned by a push more than ICP reaches. They are starts, not priors: their
        candidates' turns are still measured from the priors.
      seed, opts: as `register`.
    Returns:
      a RegistrationResult whose `seconds` cover both stages.
    """
    start = time.perf_counter()
    priors = np.asarray(priors, dtype=np.float64)
    priors = priors[None] if priors.ndim == 2 else priors
    if priors.ndim != 3 or len(priors) == 0:
        raise ValueError(f"priors must have shape (4, 4) or (K, 4, 4) with K >= 1, got {priors.shape}")
    priors = np.stack([as_transform(prior, f"prior {k}") for k, prior in enumerate(priors)])
    fit_tolerance = float(fit_tolerance)
    if not np.isfinite(fit_tolerance) or fit_tolerance < 0:
        raise ValueError(f"fit_tolerance must be a finite number >= 0, got {fit_tolerance!r}")
    recentred = np.asarray(recentre)
    if recentred.dtype != bool or recentred.shape not in ((), (len(priors),)):
        raise ValueError(f"recentre must be a bool or {len(priors)} bools (one per prior), got {recentre!r}")
    recentred = np.broadcast_to(recentred, (len(priors),))
    rotations = np.zeros((0, 3, 3)) if start_rotations is None else np.asarray(start_rotations, dtype=np.float64)
    if rotations.ndim != 3 or rotations.shape[1:] != (3, 3):
        raise ValueError(f"start_rotations must have shape (M, 3, 3), got {rotations.shape}")
    rotations = [as_rotation(rotation, f"start rotation {m}") for m, rotation in enumerate(rotations)]
    penalties = np.zeros(len(priors)) if prior_penalty_deg is None else np.asarray(prior_penalty_deg, dtype=np.float64)
    if penalties.shape != (len(priors),) or not np.all(np.isfinite(penalties)) or np.any(penalties < 0):
        raise ValueError(f"prior_penalty_deg must be {len(priors)} finite degrees >= 0 (one per prior), "
                         f"got {prior_penalty_deg!r}")
    result = register(source, target, method, seed=seed, **opts)

    # More candidates: ICP from each prior, and recentred from the priors asked for and the start rotations
    source, target = as_points(source, "source"), as_points(target, "target")
    radius = float(np.max(np.linalg.norm(target - target.mean(axis=0), axis=1)))  # register() checked it is > 0
    problem = _Problem(source=source, target=target, source_normals=None, target_normals=None,
                       camera_position=np.zeros(3), radius=radius, estimate_missing=False)  # point-to-point: no normals
    camera = opts.get("camera_position")
    camera = np.zeros(3) if camera is None else as_vector3(camera, "camera_position")
    starts = [(-1 - k, prior) for k, prior in enumerate(priors)]
    starts += [(-1 - len(priors) - k, _centred_start(source, target, prior[:3, :3], camera))
               for k, prior in enumerate(priors) if recentred[k]]
    starts += [(-1 - 2 * len(priors) - m, _centred_start(source, target, rotation, camera))
               for m, rotation in enumerate(rotations)]
    # register() measured its own candidates' flow and one-sided Chamfer already; only the new starts' need it
    candidates = [(h.index, h.transform, h.flow, h.chamfer) for h in result.hypotheses]
    for index, start in starts:
        transform = _icp(problem, source, start, estimation="point_to_point")
        flow = float(np.mean(np.linalg.norm(apply_transform(transform, source) - source, axis=1)))
        candidates.append((index, transform, flow, _one_sided_chamfer(problem, transform)))

    # Of the fitting candidates, the least turn from a prior
    chamfers = np.asarray([chamfer for *_, chamfer in candidates])
    fits = chamfers <= (1.0 + fit_tolerance) * chamfers.min()
    turns = np.asarray([min(rotation_error_deg(transform, prior) + penalty
                            for prior, penalty in zip(priors, penalties, strict=True))
                        for _, transform, _, _ in candidates])
    scores = np.where(fits, turns, np.inf)
    chosen = int(np.lexsort((chamfers, scores))[0])
    hypotheses = tuple(
        Hypothesis(index=index, transform=transform, flow=flow, chamfer=chamfer, score=float(scores[i]))
        for i, (index, transform, flow, chamfer) in enumerate(candidates)
    )
    transform = hypotheses[chosen].transform
    fitness, rmse = _fitness(problem, transform, float(opts.get("inlier_threshold", 0.1 * problem.radius)))
    return RegistrationResult(transform=transform, fitness=fitness, inlier_rmse=rmse, method=method,
                              seconds=time.perf_counter() - start, hypotheses=hypotheses, chosen=chosen)


def _rank(problem: _Problem, candidates: list[np.ndarray], chamfer_weight: float):
    """Paper's selection: rank by flow distance and by Chamfer; lowest flow_rank + w * chamfer_rank wins."""
    flows, chamfers = [], []
    for transform in candidates:
        moved = apply_transform(transform, problem.source)
        flows.append(float(np.mean(np.linalg.norm(moved - problem.source, axis=1))))
        chamfers.append(float(np.mean(problem.tree.query(moved)[0])))  # partial -> full: one-sided
    flows, chamfers = np.asarray(flows), np.asarray(chamfers)
    flow_rank = np.argsort(np.argsort(flows, kind="stable"), kind="stable")
    chamfer_rank = np.argsort(np.argsort(chamfers, kind="stable"), kind="stable")
    scores = flow_rank + chamfer_weight * chamfer_rank
    order = np.lexsort((chamfers, scores))  # ties broken by Chamfer
    hypotheses = [
        Hypothesis(index=i, transform=candidates[i], flow=float(flows[i]), chamfer=float(chamfers[i]),
                   score=float(scores[i]))
        for i in range(len(candidates))
    ]
    return hypotheses, int(order[0])


def _centred_start(source: np.ndarray, target: np.ndarray, rotation: np.ndarray, camera: np.ndarray,
                   rounds: int = 2) -> np.ndarray:
    """T_target_source with `rotation` (3, 3) that puts the source's centroid on the centroid of the part of the
    target the camera would see: a partial view's centroid sits several centimetres from the whole scan's, towards
    the camera, farther than ICP's correspondence distance reaches."""
    start = make_transform(rotation, target.mean(axis=0) - rotation @ source.mean(axis=0))
    for _ in range(rounds):  # the visible part depends on where the target sits relative to the camera
        in_source_frame = apply_transform(np.linalg.inv(start), target)
        visible = target[hidden_point_removal(in_source_frame, camera)]
        start[:3, 3] = visible.mean(axis=0) - rotation @ source.mean(axis=0)
    return start


def _one_sided_chamfer(problem: _Problem, transform: np.ndarray) -> float:
    return float(np.mean(problem.tree.query(apply_transform(transform, problem.source))[0]))


def _fitness(problem: _Problem, transform: np.ndarray, threshold: float) -> tuple[float, float]:
    distance = problem.tree.query(apply_transform(transform, problem.source))[0]
    inliers = distance < threshold
    rmse = float(np.sqrt(np.mean(distance[inliers] ** 2))) if inliers.any() else float("inf")
    return float(inliers.mean()), rmse


def _centroid_guess(source: np.ndarray, target: np.ndarray) -> np.ndarray:
    return make_transform(np.eye(3), target.mean(axis=0) - source.mean(axis=0))


def _o3d_cloud(points: np.ndarray, normals: np.ndarray | None = None) -> o3d.geometry.PointCloud:
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    if normals is not None:
        cloud.normals = o3d.utility.Vector3dVector(normals)
    return cloud


def _icp(problem: _Problem, source: np.ndarray, guess: np.ndarray, *, estimation: str,
         distance: float | None = None) -> np.ndarray:
    """Open3D ICP of `source` (already pre-rotated) to the target from `guess`; -> (4, 4)."""
    reg = o3d.pipelines.registration
    if estimation == "point_to_plane":
        target = _o3d_cloud(problem.target, problem.target_normals_or_estimate("point-to-plane ICP"))
        kind = reg.TransformationEstimationPointToPlane()
    else:
        target = _o3d_cloud(problem.target)
        kind = reg.TransformationEstimationPointToPoint()
    distance = 0.3 * problem.radius if distance is None else distance
    result = reg.registration_icp(_o3d_cloud(source), target, distance, guess, kind,
                                  reg.ICPConvergenceCriteria(max_iteration=60))
    return np.asarray(result.transformation).copy()


def _fpfh(problem: _Problem, source: np.ndarray, *, seed: int) -> np.ndarray:
    """FPFH + RANSAC global registration (Open3D), then point-to-plane ICP; -> (4, 4)."""
    reg = o3d.pipelines.registration
    voxel = 0.08 * problem.radius
    o3d.utility.random.seed(int(seed))

    def prepared(points, camera):
        down = voxel_downsample(points, voxel)
        if len(down) < 10:
            down = points
        normals = estimate_normals(down, camera_position=camera, radius=2.5 * voxel, max_nn=30)
        cloud = _o3d_cloud(down, normals)
        feature = reg.compute_fpfh_feature(cloud, o3d.geometry.KDTreeSearchParamHybrid(radius=5 * voxel, max_nn=100))
        return cloud, feature

    src_cloud, src_feat = prepared(source, problem.camera_position)
    tgt_cloud, tgt_feat = prepared(problem.target, None)
    threshold = 1.5 * voxel
    # Sparse views often leave few mutual matches; Open3D then falls back to all matches and warns.
    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        result = reg.registration_ransac_based_on_feature_matching(
            src_cloud, tgt_cloud, src_feat, tgt_feat, True, threshold,
            reg.TransformationEstimationPointToPoint(False), 3,
            [reg.CorrespondenceCheckerBasedOnEdgeLength(0.9), reg.CorrespondenceCheckerBasedOnDistance(threshold)],
            reg.RANSACConvergenceCriteria(100000, 0.999),
        )
    return _icp(problem, source, np.asarray(result.transformation), estimation="point_to_plane",
                distance=0.15 * problem.radius)


def _kiss(problem: _Problem, source: np.ndarray, guess: np.ndarray) -> np.ndarray:
    """KISS-ICP: voxel hash map of the target, robust point-to-point alignment; -> (4, 4)."""
    from kiss_icp.mapping import VoxelHashMap
    from kiss_icp.registration import Registration
    from kiss_icp.voxelization import voxel_down_sample

    voxel = 0.1 * problem.radius
    voxel_map = VoxelHashMap(voxel_size=voxel, max_distance=1e3, max_points_per_voxel=20)
    voxel_map.add_points(problem.target)
    frame = voxel_down_sample(source, 0.5 * voxel)  # KISS-ICP's own double-resolution trick
    if len(frame) < 10:
        frame = source
    registration = Registration(max_num_iterations=500, convergence_criterion=1e-4, max_num_threads=1)
    transform = guess
    # Coarse-to-fine correspondence gates (KISS's adaptive threshold needs a motion history we lack).
    for gate in (6.0 * voxel, 3.0 * voxel, 1.5 * voxel):
        transform = registration.align_points_to_map(points=frame, voxel_map=voxel_map, initial_guess=transform,
                                                     max_correspondance_distance=gate, kernel=gate / 3.0)
    return np.asarray(transform).copy()


@functools.lru_cache(maxsize=4)
def _cached_model(path: str | None):
    from .rpmnet import load_model

    return load_model(path)


def _rpmnet(problem: _Problem, starts: np.ndarray, *, n_iters: int, checkpoint: str | None, seed: int,
            threads: int = 1, coarse_iters: int = 1, keep: int = 4) -> list[np.ndarray]:
    """RPM-Net on all start rotations as one batch (target features computed once, shared by all).

    With more than `keep` starts, every start runs `coarse_iters` iterations, the `keep` with the lowest
    one-sided Chamfer distance continue for the remaining iterations (the others keep their coarse
    estimate); with one coarse iteration this cuts the cost of 24 hypotheses by 2.5x without
    changing the single-start path (measured: no loss of success, 0.88 vs 0.84 on 50 cases).
    """
    import torch

    model = _cached_model(checkpoint)
    config = model.config
    inputs = prepare_inputs(
        problem.source, problem.target, n_source=config.n_source, n_target=config.n_target,
        source_normals=problem.source_normals_or_estimate("rpmnet"),
        target_normals=problem.target_normals_or_estimate("rpmnet"),
        camera_position=problem.camera_position, seed=seed,
    )
    # One intra-op thread by default: on a shared 2-core machine a second OpenMP thread made calls
    # ~10x slower under load (measured), and the batch is small enough not to need it.
    previous_threads = torch.get_num_threads()
    torch.set_num_threads(max(1, threads))
    try:
        return _rpmnet_run(model, inputs, starts, n_iters, coarse_iters, keep)
    finally:
        torch.set_num_threads(previous_threads)


def _rpmnet_run(model, inputs, starts, n_iters, coarse_iters, keep) -> list[np.ndarray]:
    import torch

    init = np.zeros((len(starts), 3, 4), dtype=np.float32)
    init[:, :, :3] = starts  # the normalised source is centred: rotating about its centroid is a pure rotation
    src = torch.from_numpy(inputs.source)[None]
    src_n = torch.from_numpy(inputs.source_normals)[None]
    tgt = torch.from_numpy(inputs.target)
    with torch.inference_mode():
        cache = model.encode_target(tgt[None], torch.from_numpy(inputs.target_normals)[None])
        if len(starts) <= keep or n_iters <= coarse_iters:
            estimates = model(src, src_n, cache, n_iters=n_iters, init=torch.from_numpy(init))[0][-1]
        else:
            estimates = model(src, src_n, cache, n_iters=coarse_iters, init=torch.from_numpy(init))[0][-1].clone()
            moved = src[0] @ estimates[:, :, :3].transpose(1, 2) + estimates[:, :, 3].unsqueeze(1)
            chamfer = torch.cdist(moved, tgt[None]).min(dim=2).values.mean(dim=1)
            best = torch.argsort(chamfer)[:keep]
            refined = model(src, src_n, cache, n_iters=n_iters - coarse_iters, init=estimates[best])[0][-1]
            estimates[best] = refined
    out = []
    for estimate in estimates.double().numpy():
        out.append(inputs.to_metric(make_transform(estimate[:, :3], estimate[:, 3])))
    return out
