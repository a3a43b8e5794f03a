"""Perception glue: a camera frame becomes the policy's observation (object + background points, goal flow).

The pose source is pluggable: the simulator's ground truth (training, the paper's simulation results),
registration of the observed object points against the object's full scan placed at its goal in every frame
(deployment, as the paper does), or the same registration tracked from the episode's start (a box's symmetric
poses look alike in one frame; the tracker keeps the one it started on). A pose source has
`start_episode(scene)`, called once the episode's scene has settled, `expect_push(scene, object_points, contact,
push)`, called before each primitive, and `relative_goal_base(scene, points)`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import ptreg
from legmanip.flow import goal_flow, relative_goal_base
from legmanip.geometry import invert, make_transform, rotation_about_axis, transform_points


@dataclass(frozen=True, kw_only=True)
class PerceptionConfig:
    """How a camera frame is turned into points for the policy."""

    n_object: int = 400
    n_background: int = 400
    segmentation: str = "labels"  # "labels": the simulator's segmentation; "ptreg": plane + clustering
    min_object_points: int = 10
    background_max_range_m: float = 0.8  # background points farther than this from the base are dropped


@dataclass(frozen=True, kw_only=True)
class Perceived:
    """The observed clouds of one frame, in the robot base frame (m)."""

    object_points: np.ndarray  # (n_object, 3) float32
    background_points: np.ndarray  # (n_background, 3) float32
    raw_object_points: np.ndarray  # (M, 3) float32, before downsampling


class PerceptionError(RuntimeError):
    """The camera does not see enough of the object to act on."""


def split_clouds(frame, object_name: str, config: PerceptionConfig, seed: int = 0) -> Perceived:
    """Returns the object and background clouds of a legsim camera frame, downsampled to exact counts.

    Args:
      frame: a legsim CameraFrame (points (N, 3) in the base frame, point_labels, label_names).
      object_name: the object to manipulate.
      config: counts and segmentation mode.
      seed: for the downsampling.
    """
    points = np.asarray(frame.points, dtype=np.float32)
    if config.segmentation == "labels":
        ids = {name: label for label, name in frame.label_names.items()}
        if object_name not in ids:
            raise PerceptionError(f"object {object_name!r} is not in the camera's labels {sorted(ids)}")
        is_object = frame.point_labels == ids[object_name]
        is_background = frame.point_labels == ids.get("ground", -1)
    elif config.segmentation == "ptreg":
        # No simulator labels: RANSAC ground plane, then the largest cluster above it is the object.
        # The robot's own leg may be in view; clusters are chosen by ptreg (largest first).
        segmented = ptreg.segment_objects(points)
        is_object = np.zeros(len(points), dtype=bool)
        is_object[segmented.object_indices] = True
        is_background = np.zeros(len(points), dtype=bool)
        is_background[segmented.ground_indices] = True
    else:
        raise ValueError(f"unknown segmentation {config.segmentation!r}; expected 'labels' or 'ptreg'")

    object_points = points[is_object]
    if len(object_points) < config.min_object_points:
        raise PerceptionError(
            f"the camera sees {len(object_points)} points of {object_name!r}, fewer than "
            f"{config.min_object_points}")
    background = points[is_background]
    background = background[np.linalg.norm(background[:, :2], axis=1) < config.background_max_range_m]
    if len(background) < config.min_object_points:
        raise PerceptionError(f"the camera sees only {len(background)} background points")

    # Downsample to the policy's exact counts
    object_sampled = object_points[ptreg.downsample_to_count(object_points, config.n_object, seed=seed)]
    background_sampled = background[ptreg.downsample_to_count(background, config.n_background, seed=seed + 1)]
    return Perceived(
        object_points=np.asarray(object_sampled, dtype=np.float32),
        background_points=np.asarray(background_sampled, dtype=np.float32),
        raw_object_points=object_points,
    )


class GroundTruthPose:
    """Pose source that reads the object's pose from the simulator."""

    name = "ground_truth"

    def start_episode(self, scene) -> None:
        """Nothing to reset: the simulator knows every pose."""

    def expect_push(self, scene, object_points_base, contact_base, push_base) -> None:
        """Nothing to predict: the simulator knows every pose."""

    def relative_goal_base(self, scene, observed_points_base: np.ndarray | None = None) -> np.ndarray:
        """Returns T_goal_current in the base frame (4x4) from the simulator's object pose.

        Args:
          scene: the live EpisodeScene (simulator, object name, goal pose).
          observed_points_base: unused; the simulator knows the pose.
        """
        return relative_goal_base(scene.base_pose(), scene.object_pose(), scene.goal_pose)


class RegistrationPose:
    """Pose source that registers the observed object points to the object's full scan placed at the goal.

    This is the deployed system's path (paper, Point-cloud Registration Module): the simulator's pose is
    not used, only the camera's points and the known goal.
    """

    name = "registration"

    def __init__(self, method: str = "multi-rpmnet+icp", **options):
        """`method` and `options` go to `ptreg.register`."""
        self.method = method
        self.options = options
        self.last_result = None

    def start_episode(self, scene) -> None:
        """Nothing to reset: every frame is registered on its own."""
        self.last_result = None

    def expect_push(self, scene, object_points_base, contact_base, push_base) -> None:
        """Nothing to predict: every frame is registered on its own."""

    def relative_goal_base(self, scene, observed_points_base: np.ndarray | None = None) -> np.ndarray:
        """Returns T_goal_current in the base frame (4x4) registered from the observed points.

        Args:
          scene: the live EpisodeScene (its goal pose and the object's full scan, `model_points`).
          observed_points_base: (M, 3) the object points the camera sees, base frame (m).
        """
        if observed_points_base is None:
            raise ValueError("registration needs the observed object points")
        goal_in_base = invert(scene.base_pose()) @ scene.goal_pose
        target = transform_points(goal_in_base, scene.model_points)
        # Source normals face the camera that saw the points (the head camera, base frame). Flow and Chamfer
        # ranks weigh equally: the tasks' boxes are symmetric, and only the flow rank (least motion) tells a
        # box from its 180-degree turn; measured on 4 box-push-random resets: 3/4 sub-mm with weight 1,
        # 1/4 with 4, 0/4 with ptreg's Chamfer-first default.
        options = {"camera_position": scene.sim.camera_pose_base("head")[:3, 3], "chamfer_weight": 1.0} | self.options
        result = ptreg.register(np.asarray(observed_points_base, dtype=np.float64), target, method=self.method,
                                **options)
        self.last_result = result
        return result.transform


class TrackingPose:
    """Pose source that tracks the object by registration from the episode's start.

    The first frame's relative goal is the task's command (the goal pose relative to the start pose, exact by
    definition). Every later frame is registered to the full scan at the goal (`ptreg.register_near`) near two
    priors, the last estimate and the goal itself: of the candidates that fit, the one that turned least from
    where the object was or from where it was sent. A box's symmetric poses fit a frame equally well; tracking
    keeps the one the episode started on while the object turns less than half its symmetry angle per step,
    and the goal prior catches a commanded flip, which turns it 90 degrees in one step. A push can turn a box by
    more than that; the push's lever about the object's centroid says which way, so candidates that turned the
    other way by more than `min_turn_deg` are dropped first (`expect_push`).

    In an episode whose goal flips the object (tilts its up axis by more than `flip_tilt_deg`), ICP also starts
    at the goal's rotation with the centroids aligned: a flipped box is still 10-20 cm short of its goal, and ICP
    from the goal itself settles on a wrong fit. There a push that tips the object the way its goal still tilts
    it is expected to flip it: for the next frame a turn from the last estimate counts `flip_bias_deg` more,
    since a box whose sides are nearly equal looks the same flipped or not, and the flip mostly comes up.

    A push can also turn an object by 40-95 degrees, beyond what ICP from the last estimate reaches, so ICP also
    starts at the last estimate turned about the vertical by each of `turn_samples_deg`, both ways, recentred (ptreg
    `start_rotations`: starts, not priors, so turns are still measured from the last estimate and the goal).
    """

    name = "tracking"

    def __init__(self, method: str = "multi-rpmnet+icp", fit_tolerance: float = 0.1, *, min_lever_m: float = 0.01,
                 min_turn_deg: float = 10.0, flip_tilt_deg: float = 45.0, flip_bias_deg: float = 45.0,
                 turn_samples_deg: tuple[float, ...] = (45.0, 90.0), **options):
        """`method`, `fit_tolerance` and `options` go to `ptreg.register_near`; `min_lever_m` is the smallest lever of
        a push (m) whose turn direction is trusted, `min_turn_deg` the turn against it that rules a candidate out;
        `flip_tilt_deg` the goal's tilt (deg) above which a tipping push is a flip, `flip_bias_deg` what a turn from
        the last estimate then costs (deg; 0: nothing); `turn_samples_deg` the turns about the vertical (deg, each
        both ways) by which the last estimate is also turned to start ICP, recentred (() for none)."""
        if not all(np.isfinite(turn) and turn > 0.0 for turn in turn_samples_deg):
            raise ValueError(f"turn_samples_deg must be finite angles > 0 (deg), got {turn_samples_deg!r}")
        if not (np.isfinite(flip_bias_deg) and flip_bias_deg >= 0.0):
            raise ValueError(f"flip_bias_deg must be a finite angle >= 0 (deg), got {flip_bias_deg!r}")
        self.method = method
        self.fit_tolerance = fit_tolerance
        self.min_lever_m = min_lever_m
        self.min_turn_deg = min_turn_deg
        self.flip_tilt_deg = flip_tilt_deg
        self.flip_bias_deg = flip_bias_deg
        self.turn_samples_deg = tuple(float(turn) for turn in turn_samples_deg)
        self.options = options
        self.last_result = None
        self._scene = None
        self._relative_world = None  # the last estimate of T_goal_current, world frame
        self._at_start = False
        self._expected_turn = None  # (sign, world axis) of the yaw the last push should have caused, or None
        self._flip_expected = False  # whether the last push should have flipped the object
        self._flip_goal = False  # whether the episode's goal flips the object

    def start_episode(self, scene) -> None:
        """Starts tracking from the settled start pose: the relative goal is then the task's command."""
        self._scene = scene
        self._relative_world = scene.goal_pose @ invert(scene.start_pose)
        self._at_start = True
        self._expected_turn = None
        self._flip_expected = False
        up = np.array([0.0, 0.0, 1.0])
        self._flip_goal = tilt_deg(up, self._relative_world[:3, :3] @ up) > self.flip_tilt_deg
        self.last_result = None

    def expect_push(self, scene, object_points_base, contact_base, push_base) -> None:
        """Notes which way the primitive about to run should turn the object about the vertical, if it can tell,
        and whether it should flip it.

        Args:
          scene: the live EpisodeScene.
          object_points_base: (N, 3) the object points the primitive was chosen on, base frame (m).
          contact_base: (3,) the commanded contact point, base frame (m).
          push_base: (3,) the commanded push, base frame (m).
        """
        contact, push = np.asarray(contact_base, dtype=np.float64), np.asarray(push_base, dtype=np.float64)
        centroid = np.asarray(object_points_base, dtype=np.float64).mean(axis=0)
        sign = push_turn_sign(contact, centroid, push, self.min_lever_m)
        base = scene.base_pose()
        self._expected_turn = (sign, base[:3, 2].copy()) if sign else None
        if self._flip_goal:  # the vertical, and where the goal takes the object's up axis, in the base frame
            up_base = base[:3, :3].T @ np.array([0.0, 0.0, 1.0])
            goal_up_base = base[:3, :3].T @ self._relative_world[:3, :3] @ np.array([0.0, 0.0, 1.0])
            self._flip_expected = push_flips(contact, centroid, push, up_base, goal_up_base, self.flip_tilt_deg)

    def relative_goal_base(self, scene, observed_points_base: np.ndarray | None = None) -> np.ndarray:
        """Returns T_goal_current in the base frame (4x4), tracked by registration from the start.

        Args:
          scene: the live EpisodeScene this tracker was started on (`start_episode`).
          observed_points_base: (M, 3) the object points the camera sees, base frame (m).
        """
        if scene is None or scene is not self._scene:
            raise RuntimeError("call start_episode(scene) before tracking an episode's object")
        if observed_points_base is None:
            raise ValueError("registration needs the observed object points")
        base = scene.base_pose()
        if self._at_start:  # the object has not moved since the start pose
            self._at_start = False
            return invert(base) @ self._relative_world @ base
        target = transform_points(invert(base) @ scene.goal_pose, scene.model_points)
        prior = invert(base) @ self._relative_world @ base
        options = {"camera_position": scene.sim.camera_pose_base("head")[:3, 3]} | self.options
        # The priors: the last estimate and the goal. Once a box has flipped, the goal's rotation is near right while
        # the box is still short of it, so in a flip episode ICP also starts there with the centroids aligned; and
        # at the last estimate turned about the vertical, for a push that turned the object more than ICP reaches.
        flip, self._flip_expected = self._flip_expected, False
        turned = []
        for turn in self.turn_samples_deg:
            for signed in (turn, -turn):
                turn_back = make_transform(rotation_about_axis("z", -np.radians(signed)), np.zeros(3))
                turned.append((invert(base) @ self._relative_world @ turn_back @ base)[:3, :3])
        result = ptreg.register_near(np.asarray(observed_points_base, dtype=np.float64), target,
                                     np.stack([prior, np.eye(4)]), method=self.method,
                                     fit_tolerance=self.fit_tolerance,
                                     prior_penalty_deg=[self.flip_bias_deg if flip else 0.0, 0.0],
                                     recentre=[False, self._flip_goal], start_rotations=turned or None, **options)
        self.last_result = result
        chosen = result.transform
        if self._expected_turn is not None:
            chosen = self._agreeing_with_push(result, base)
            self._expected_turn = None
        self._relative_world = base @ chosen @ invert(base)
        return chosen

    def _agreeing_with_push(self, result, base: np.ndarray) -> np.ndarray:
        """Of the fitting candidates, the least turn from a prior among those not turned against the push."""
        sign, axis = self._expected_turn
        fitting = [h for h in result.hypotheses if np.isfinite(h.score)]

        def against(hypothesis) -> bool:
            # The object's rotation since the last estimate, world frame: P_k P_{k-1}^-1 = T_k^-1 T_{k-1}
            moved = invert(base @ hypothesis.transform @ invert(base)) @ self._relative_world
            yaw = yaw_about_deg(moved[:3, :3], axis)
            return np.sign(yaw) == -sign and abs(yaw) > self.min_turn_deg

        pool = [h for h in fitting if not against(h)] or fitting
        return min(pool, key=lambda h: (h.score, h.chamfer)).transform


def push_turn_sign(contact: np.ndarray, centroid: np.ndarray, push: np.ndarray, min_lever_m: float) -> int:
    """Returns which way a push turns an object about the vertical: +1 (counter-clockwise), -1, or 0 if it cannot
    tell (a lever under `min_lever_m`, no horizontal push, or a push more up or down than across: a flip).

    Args:
      contact: (3,) the contact point; centroid: (3,) the object's; push: (3,) the push vector; one frame, z up (m).
    """
    lever, across = (contact - centroid)[:2], push[:2]
    length = float(np.linalg.norm(across))
    if length == 0.0 or abs(push[2]) > length:
        return 0
    torque = float(lever[0] * across[1] - lever[1] * across[0])
    return int(np.sign(torque)) if abs(torque) / length > min_lever_m else 0


def push_flips(contact: np.ndarray, centroid: np.ndarray, push: np.ndarray, up: np.ndarray, goal_up: np.ndarray,
               min_tilt_deg: float) -> bool:
    """Returns whether a push should flip an object: its goal tilts the object's up axis by more than
    `min_tilt_deg`, the contact is above the centroid, and the push's torque about the centroid tips the object
    the way the goal tilts it.

    Args:
      contact: (3,) the contact point; centroid: (3,) the object's; push: (3,) the push vector (m).
      up: (3,) the unit vertical; goal_up: (3,) where the goal takes the object's present up axis (unit); one frame.
    """
    lever = contact - centroid
    if tilt_deg(up, goal_up) <= min_tilt_deg or lever @ up <= 0.0:
        return False
    return float(np.cross(lever, push) @ np.cross(up, goal_up)) > 0.0


def tilt_deg(up: np.ndarray, goal_up: np.ndarray) -> float:
    """Returns the angle (deg) between two unit vectors (3,), e.g. the vertical and where a goal takes it."""
    return float(np.degrees(np.arccos(np.clip(up @ goal_up, -1.0, 1.0))))


def yaw_about_deg(rotation: np.ndarray, axis: np.ndarray) -> float:
    """Returns the signed angle (deg) of a rotation (3, 3) about a unit `axis` (3,): its rotation vector along it.

    A half turn's direction is arbitrary; it counts as positive.
    """
    angle = float(np.arccos(np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0)))
    if angle < 1e-9:
        return 0.0
    if np.pi - angle < 1e-6:
        axis_of_turn = np.sqrt(np.clip((np.diag(rotation) + 1.0) / 2.0, 0.0, None))
        return float(np.degrees(angle * abs(axis_of_turn @ axis)))
    skew = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]])
    return float(np.degrees(angle * (skew / (2.0 * np.sin(angle))) @ axis))


def make_pose_source(name: str, **options):
    """Returns a pose source by name: 'ground_truth', 'registration[:<ptreg method>]' or 'tracking[:<method>]'."""
    if name == "ground_truth":
        return GroundTruthPose()
    for prefix, kind in (("registration", RegistrationPose), ("tracking", TrackingPose)):
        if name == prefix or name.startswith(prefix + ":"):
            method = name.split(":", 1)[1] if ":" in name else "multi-rpmnet+icp"
            return kind(method, **options)
    raise ValueError(f"unknown pose source {name!r}; expected 'ground_truth', 'registration[:method]' or "
                     "'tracking[:method]'")


def observation_flow(points_base: np.ndarray, relative_goal_base: np.ndarray) -> np.ndarray:
    """Returns the goal flow (N, 3) float32 at observed points, all in the base frame."""
    return goal_flow(points_base, relative_goal_base).astype(np.float32)
