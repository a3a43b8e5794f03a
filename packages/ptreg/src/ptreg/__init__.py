"""Point-cloud processing and registration (ICP, FPFH, KISS-ICP, RPM-Net, multi-hypothesis)."""

__version__ = "0.1.6"

from .metrics import chamfer_distance, mean_flow, mean_flow_error, rotation_error_deg, translation_error
from .processing import (
    ObjectSegmentation,
    PlaneSegmentation,
    downsample_to_count,
    estimate_normals,
    farthest_point_sample,
    hidden_point_removal,
    segment_objects,
    segment_plane,
    voxel_downsample,
)
from .registration import Hypothesis, RegistrationResult, available_methods, register, register_near

__all__ = [
    "__version__",
    "Hypothesis",
    "ObjectSegmentation",
    "PlaneSegmentation",
    "RegistrationResult",
    "available_methods",
    "chamfer_distance",
    "downsample_to_count",
    "estimate_normals",
    "farthest_point_sample",
    "hidden_point_removal",
    "mean_flow",
    "mean_flow_error",
    "register",
    "register_near",
    "rotation_error_deg",
    "segment_objects",
    "segment_plane",
    "translation_error",
    "voxel_downsample",
]
