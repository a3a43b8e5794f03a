"""The one preprocessing path RPM-Net sees, in training and at inference.

Normals (if not given) from Open3D: the partial source's toward its camera, the full target's outward.
Both clouds are downsampled to fixed counts by farthest-point sampling, each is centred on its own
centroid and both are scaled by ONE factor that puts the full target in the unit sphere.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import make_transform
from .processing import downsample_to_count, estimate_normals

NORMAL_RADIUS_FRACTION = 0.2  # of the target's radius: 1 cm for a 10 cm object


@dataclass(frozen=True, kw_only=True)
class RPMInputs:
    """Normalised clouds (float32) and the similarity maps back: x_norm = scale * (x - centre)."""

    source: np.ndarray
    source_normals: np.ndarray
    target: np.ndarray
    target_normals: np.ndarray
    scale: float
    source_centre: np.ndarray
    target_centre: np.ndarray

    def to_metric(self, transform_normalised: np.ndarray) -> np.ndarray:
        """Map a (4, 4) transform between the normalised clouds back to T_target_source in metres."""
        rotation = transform_normalised[:3, :3]
        translation = transform_normalised[:3, 3] / self.scale + self.target_centre - rotation @ self.source_centre
        return make_transform(rotation, translation)


def normal_radius(target: np.ndarray) -> float:
    """Normal-estimation radius (m) scaled to the object size."""
    return NORMAL_RADIUS_FRACTION * float(np.max(np.linalg.norm(target - target.mean(axis=0), axis=1)))


def prepare_inputs(
    source: np.ndarray,
    target: np.ndarray,
    *,
    n_source: int,
    n_target: int,
    source_normals: np.ndarray | None = None,
    target_normals: np.ndarray | None = None,
    camera_position: np.ndarray | None = None,
    seed: int = 0,
) -> RPMInputs:
    """Return RPM-Net inputs for a partial source (N, 3) m and full target (M, 3) m (validated arrays)."""
    radius = normal_radius(target)
    if source_normals is None:
        camera = np.zeros(3) if camera_position is None else camera_position
        source_normals = estimate_normals(source, camera_position=camera, radius=radius)
    if target_normals is None:
        target_normals = estimate_normals(target, camera_position=None, radius=radius)
    src_idx = downsample_to_count(source, n_source, seed=seed)
    tgt_idx = downsample_to_count(target, n_target, seed=seed + 1)
    source, source_normals = source[src_idx], source_normals[src_idx]
    target, target_normals = target[tgt_idx], target_normals[tgt_idx]
    source_centre = source.mean(axis=0)
    target_centre = target.mean(axis=0)
    scale = 1.0 / max(float(np.max(np.linalg.norm(target - target_centre, axis=1))), 1e-9)
    return RPMInputs(
        source=((source - source_centre) * scale).astype(np.float32),
        source_normals=source_normals.astype(np.float32),
        target=((target - target_centre) * scale).astype(np.float32),
        target_normals=target_normals.astype(np.float32),
        scale=scale,
        source_centre=source_centre,
        target_centre=target_centre,
    )
