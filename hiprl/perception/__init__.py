"""Object detection: per-view 3D detections (GT now, learned later) and their fusion over time."""

from hiprl.perception.detector import Detection, Detector, GroundTruthDetector, iquad_class_of_instance
from hiprl.perception.fusion import DetectionFusion, FusionResult
from hiprl.perception.geometry import Intrinsics, backproject, camera_axes, instance_in_box, project

__all__ = [
    "Detection",
    "DetectionFusion",
    "Detector",
    "FusionResult",
    "GroundTruthDetector",
    "Intrinsics",
    "backproject",
    "camera_axes",
    "instance_in_box",
    "iquad_class_of_instance",
    "project",
]
