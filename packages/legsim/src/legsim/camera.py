"""The egocentric depth camera: mounting, pinhole intrinsics, noise model and back-projection.

Camera frame convention (``T_base_camera``): the optical frame of OpenCV, x right, y down, z along
the viewing direction. Depth is the z coordinate in that frame (not the ray length), in metres;
pixels without a return (dropout) have depth 0 and label -1.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

NO_RETURN_LABEL = -1
"""Segmentation label of pixels without a depth return."""


@dataclass(frozen=True, kw_only=True)
class CameraConfig:
    """A depth camera rigidly mounted on the trunk."""

    name: str = "head"
    position_base: tuple[float, float, float] = (0.24, 0.0, 0.14)  # m, trunk frame (paper)
    pitch_down_deg: float = 65.0  # rotation about the trunk y axis (paper)
    horizontal_fov_deg: float = 71.36  # (paper)
    width: int = 320  # REFERENCES.md: 320 x 240 gives ~500 pixels on a 5 cm object at 0.45 m
    height: int = 240
    near: float = 0.02  # m
    far: float = 4.0  # m

    def __post_init__(self):
        if self.width <= 0 or self.height <= 0:
            raise ValueError(f"camera resolution must be positive, got {self.width}x{self.height}")
        if not 0 < self.horizontal_fov_deg < 180:
            raise ValueError(f"horizontal_fov_deg must be in (0, 180), got {self.horizontal_fov_deg}")

    @property
    def fx(self) -> float:
        """Focal length in pixels (square pixels: fy = fx)."""
        return (self.width / 2.0) / np.tan(np.radians(self.horizontal_fov_deg) / 2.0)

    @property
    def vertical_fov_deg(self) -> float:
        """Vertical field of view implied by the horizontal one and the aspect ratio, degrees."""
        return float(np.degrees(2.0 * np.arctan((self.height / 2.0) / self.fx)))

    @property
    def intrinsics(self) -> np.ndarray:
        """Pinhole matrix K (3, 3); pixel (u, v) centres at integer coordinates, (0, 0) top left."""
        return np.array(
            [[self.fx, 0.0, (self.width - 1) / 2.0], [0.0, self.fx, (self.height - 1) / 2.0], [0.0, 0.0, 1.0]]
        )

    @property
    def pose_base(self) -> np.ndarray:
        """T_base_camera (4, 4): the optical frame (x right, y down, z forward) in the trunk frame."""
        pitch = np.radians(self.pitch_down_deg)
        s, c = np.sin(pitch), np.cos(pitch)
        forward = np.array([c, 0.0, -s])
        right = np.array([0.0, -1.0, 0.0])
        down = np.cross(forward, right)
        T = np.eye(4)
        T[:3, 0], T[:3, 1], T[:3, 2] = right, down, forward
        T[:3, 3] = self.position_base
        return T


HEAD_CAMERA = CameraConfig()
"""The paper's head camera at 320 x 240."""


@dataclass(frozen=True, kw_only=True)
class DepthNoise:
    """Sensor noise: Gaussian depth noise growing with range, and random pixel dropout.

    The noise draws come from the simulator's generator (seeded by ``reset(seed)``) unless ``seed``
    is given, so a seeded episode gives the same noisy frames.
    """

    depth_std_m: float = 0.002  # constant part of the standard deviation, m
    depth_std_per_m: float = 0.0  # plus this many metres of standard deviation per metre of depth
    dropout: float = 0.0  # probability that a pixel has no return
    seed: int | None = None

    def __post_init__(self):
        if self.depth_std_m < 0 or self.depth_std_per_m < 0:
            raise ValueError("depth noise standard deviations must be >= 0")
        if not 0.0 <= self.dropout < 1.0:
            raise ValueError(f"dropout must be in [0, 1), got {self.dropout}")

    def apply(self, depth: np.ndarray, labels: np.ndarray, rng: np.random.Generator) -> None:
        """Perturb ``depth`` (H, W) in place; dropped pixels get depth 0 and label -1."""
        valid = depth > 0
        if self.depth_std_m > 0 or self.depth_std_per_m > 0:
            std = self.depth_std_m + self.depth_std_per_m * depth
            depth += (rng.standard_normal(depth.shape) * std).astype(depth.dtype) * valid
            np.maximum(depth, 0.0, out=depth)
        if self.dropout > 0:
            drop = rng.random(depth.shape) < self.dropout
            depth[drop] = 0.0
            labels[drop] = NO_RETURN_LABEL


@dataclass(frozen=True, kw_only=True)
class CameraFrame:
    """One depth capture: image-space arrays plus the labelled point cloud in the BASE frame."""

    depth: np.ndarray  # (H, W) float32, m; 0 = no return
    segmentation: np.ndarray  # (H, W) int32 label ids; -1 = no return
    label_names: dict[int, str]  # label id -> "ground" | "robot" | object name
    points: np.ndarray  # (N, 3) float32, trunk (base) frame, m
    point_labels: np.ndarray  # (N,) int32
    camera_pose_base: np.ndarray  # (4, 4) T_base_camera (optical frame)
    intrinsics: np.ndarray  # (3, 3) K
    time: float  # simulation time of the capture, s

    def label_id(self, name: str) -> int:
        """The label id of ``name`` ("ground", "robot" or an object name)."""
        for key, value in self.label_names.items():
            if value == name:
                return key
        raise KeyError(f"unknown label {name!r}; labels are {sorted(self.label_names.values())}")

    def points_of(self, name: str) -> np.ndarray:
        """Points (M, 3) float32 in the base frame labelled ``name``."""
        return self.points[self.point_labels == self.label_id(name)]


@functools.lru_cache(maxsize=16)
def _pixel_rays(camera: CameraConfig) -> tuple[np.ndarray, np.ndarray]:
    """Normalised image coordinates ((u - cx) / fx, (v - cy) / fy), each (H, W) float64, read-only."""
    K = camera.intrinsics
    u = (np.arange(camera.width) - K[0, 2]) / K[0, 0]
    v = (np.arange(camera.height) - K[1, 2]) / K[1, 1]
    ru, rv = np.meshgrid(u, v)
    ru.setflags(write=False)
    rv.setflags(write=False)
    return ru, rv


def backproject(depth: np.ndarray, labels: np.ndarray, camera: CameraConfig) -> tuple[np.ndarray, np.ndarray]:
    """Points (N, 3) float32 in the BASE frame and their labels (N,) for pixels with depth > 0.

    ``depth`` (H, W) is the optical-frame z in metres; ``labels`` (H, W) int label ids.
    """
    valid = depth > 0
    ru, rv = _pixel_rays(camera)
    z = depth[valid].astype(np.float64)
    x = ru[valid] * z
    y = rv[valid] * z
    T = camera.pose_base
    # Explicit 3x3 product: a BLAS matmul on (N, 3) wakes OpenBLAS threads that spin on a busy CPU.
    pts = np.empty((len(z), 3), dtype=np.float32)
    for row in range(3):
        pts[:, row] = T[row, 0] * x + T[row, 1] * y + T[row, 2] * z + T[row, 3]
    return pts, labels[valid].astype(np.int32)


def plane_depth(camera: CameraConfig, T_world_camera: np.ndarray) -> np.ndarray:
    """Depth (H, W) of the ground plane z = 0 seen by the camera at pose ``T_world_camera``; 0 where
    the ray misses it or the hit lies beyond the far plane."""
    ru, rv = _pixel_rays(camera)
    rays_world_z = T_world_camera[2, 0] * ru + T_world_camera[2, 1] * rv + T_world_camera[2, 2]
    origin_z = T_world_camera[2, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = -origin_z / rays_world_z
    depth[~np.isfinite(depth) | (depth <= 0) | (depth > camera.far)] = 0.0
    return depth
