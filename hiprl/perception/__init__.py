"""Object detection: per-view 3D detections (GT or learned from RGB), the agent's depth, and
the detections' fusion over time."""

from importlib import import_module

from hiprl.perception.detector import (
    DepthEstimator,
    Detection,
    Detector,
    GroundTruthDetector,
    SensorDepth,
    depth_estimator_of,
    iquad_class_of_instance,
)
from hiprl.perception.fusion import DetectionFusion, FusionResult
from hiprl.perception.geometry import Intrinsics, backproject, camera_axes, project

#: Names imported on first use, by module: they need torch, the rest of the package does not.
_LAZY_NAMES = {"FrameDataset": "dataset", "open_dataset": "dataset", "LearnedDetector": "learned"}


def __getattr__(name: str):
    if name in _LAZY_NAMES:
        return getattr(import_module(f"hiprl.perception.{_LAZY_NAMES[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "DepthEstimator",
    "Detection",
    "DetectionFusion",
    "Detector",
    "FrameDataset",
    "FusionResult",
    "GroundTruthDetector",
    "Intrinsics",
    "LearnedDetector",
    "SensorDepth",
    "backproject",
    "camera_axes",
    "depth_estimator_of",
    "iquad_class_of_instance",
    "open_dataset",
    "project",
]
