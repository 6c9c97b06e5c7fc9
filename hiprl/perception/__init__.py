"""Object detection: per-view 3D detections (GT now, learned later) and their fusion over time."""

from hiprl.perception.detector import Detection, Detector, GroundTruthDetector, iquad_class_of_instance
from hiprl.perception.fusion import DetectionFusion, FusionResult
from hiprl.perception.geometry import Intrinsics, backproject, camera_axes, instance_in_box, project

#: Names of hiprl.perception.dataset, imported on first use: it needs torch, the rest of the package does not.
_DATASET_NAMES = ("FrameDataset", "open_dataset")


def __getattr__(name: str):
    if name in _DATASET_NAMES:
        from hiprl.perception import dataset

        return getattr(dataset, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "Detection",
    "DetectionFusion",
    "Detector",
    "FrameDataset",
    "FusionResult",
    "GroundTruthDetector",
    "Intrinsics",
    "backproject",
    "camera_axes",
    "instance_in_box",
    "iquad_class_of_instance",
    "open_dataset",
    "project",
]
