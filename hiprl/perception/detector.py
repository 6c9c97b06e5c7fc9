"""Object detectors: one view in, 3D detections in the world frame out.

A detector sees only what an agent could: the observation (images and pose)
and the camera intrinsics, never the simulator's metadata. The GT detector
reads the simulator's instance masks and depth; a learned one predicts masks
and depth from RGB and returns the same `Detection`s, so everything
downstream (fusion, knowledge, planner) is shared.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from hiprl.knowledge.records import Box3D
from hiprl.ontology import IQUAD, class_of_instance, is_receptacle_class
from hiprl.perception.colour import colour_feature
from hiprl.perception.geometry import Intrinsics, backproject
from hiprl.perception.labels import class_in_vocabulary
from hiprl.sim.types import AgentPose, Observation


@dataclass(frozen=True)
class Detection:
    """One object seen in one view.

    `object_class` is a class of the scene's vocabulary (hiprl.ontology: IQUAD's small
    objects and receptacles, or EQA's furniture and doorways);
    `instance_id` is the simulator's id when the detector knows it (GT does,
    a learned detector does not), which lets fusion tell two touching objects
    apart and lets interactions name their target. `point` is an image point
    (x, y in [0, 1], x rightwards, y downwards) on the detection's own pixels,
    the one nearest their mean: what an interaction names when no id is known.
    `colour` is the colour feature of its pixels (hiprl.perception.colour) when the
    observation carried RGB, else None.
    """

    object_class: str
    box: Box3D
    score: float
    pixels: int
    instance_id: str | None = None
    point: tuple[float, float] | None = None
    colour: tuple[float, ...] | None = None

    @property
    def is_receptacle(self) -> bool:
        return is_receptacle_class(self.object_class)


@runtime_checkable
class Detector(Protocol):
    #: the observation modalities `detect` needs
    modalities: tuple[str, ...]

    def detect(self, observation: Observation, intrinsics: Intrinsics) -> list[Detection]: ...


@runtime_checkable
class DepthEstimator(Protocol):
    """Where the agent's depth comes from, for its free-space map and coverage: a depth
    camera (`SensorDepth`) or a network's prediction from RGB (the learned detector)."""

    #: the observation modalities `depth` needs
    depth_modalities: tuple[str, ...]
    #: the typical relative error of `depth` (0 for a depth camera): the Navigator widens its
    #: floor and obstacle height tests by it, so that the error does not put walls on the floor
    depth_relative_error: float

    def depth(self, observation: Observation, intrinsics: Intrinsics) -> np.ndarray | None:
        """(H, W) float32 z-depth in metres of the observation's view; None when it has none."""
        ...


@dataclass(frozen=True)
class SensorDepth:
    """The simulator's depth image, as a depth camera gives it (`perception=gt`)."""

    depth_modalities: tuple[str, ...] = ("depth",)
    depth_relative_error: float = 0.0

    def depth(self, observation: Observation, intrinsics: Intrinsics) -> np.ndarray | None:
        return observation.depth


def depth_estimator_of(detector: Detector) -> DepthEstimator:
    """The depth the detector was configured to lift its masks with (`depth_estimator`), else
    the detector itself when it predicts depth (one network run gives both), else the sensor's."""
    configured = getattr(detector, "depth_estimator", None)
    if configured is not None:
        return configured
    return detector if isinstance(detector, DepthEstimator) else SensorDepth()


def iquad_class_of_instance(instance_id: str) -> str | None:
    """IQUAD class of a simulator id ("Cabinet|+00.68|+02.02|-02.46", "Mug|1"), None if outside IQUAD."""
    return class_in_vocabulary(instance_id, IQUAD)


def box_of_pixels(pixels: np.ndarray, depth: np.ndarray, pose: AgentPose, intrinsics: Intrinsics,
                  min_pixels: int) -> tuple[Box3D, int, tuple[float, float]] | None:
    """The world-frame box around an object's pixels (flat indices into the (H, W) `depth`
    image), how many pixels made it and the image point (x, y in [0, 1]) of the one nearest
    their mean; only pixels with a valid depth count, and fewer than `min_pixels` of them
    make no box (a sliver says little about where it is)."""
    values = depth.ravel()[pixels]
    valid = np.isfinite(values) & (values > 0)
    pixels, values = pixels[valid], values[valid]
    if len(pixels) < min_pixels:
        return None
    height, width = depth.shape
    rows, cols = pixels // width, pixels % width
    # The pixel nearest the mean lies on the object even when its outline is not convex.
    nearest = int(np.argmin((rows - rows.mean()) ** 2 + (cols - cols.mean()) ** 2))
    point = ((cols[nearest] + 0.5) / width, (rows[nearest] + 0.5) / height)
    return Box3D.around(backproject(rows, cols, values, pose, intrinsics)), len(pixels), point


@dataclass
class GroundTruthDetector:
    """`perception=gt`: the simulator's instance masks and depth, backprojected.

    Instances covering fewer than `min_pixels` pixels are ignored (a sliver at
    the image edge says little about the box). The held object is not a
    detection: it travels with the agent. With a `depth_estimator` (the learned
    network's, `perception=learned_depth`) masks are lifted with its depth instead
    of the sensor's, and the Navigator maps with it too: GT masks, learned depth.
    """

    min_pixels: int = 4
    depth_estimator: DepthEstimator | None = None
    modalities: tuple[str, ...] = field(init=False)  # what `detect` needs: segmentation and the depth's

    def __post_init__(self):
        if self.min_pixels < 1:
            raise ValueError(f"min_pixels must be at least 1, got {self.min_pixels}")
        depth = ("depth",) if self.depth_estimator is None else tuple(self.depth_estimator.depth_modalities)
        self.modalities = tuple(dict.fromkeys(("segmentation", *depth)))

    def detect(self, observation: Observation, intrinsics: Intrinsics) -> list[Detection]:
        depth = (observation.depth if self.depth_estimator is None
                 else self.depth_estimator.depth(observation, intrinsics))
        if observation.segmentation is None or depth is None:
            raise ValueError("the GT detector needs an observation with segmentation and depth")
        labels = observation.segmentation.ravel()
        counts = np.bincount(labels, minlength=len(observation.instance_ids))
        order = np.argsort(labels, kind="stable")
        starts = np.concatenate([[0], np.cumsum(counts)])
        rgb = None if observation.rgb is None else observation.rgb.reshape(-1, 3)
        detections = []
        for index in np.flatnonzero(counts >= self.min_pixels):
            instance_id = observation.instance_ids[index]
            if index == 0 or instance_id == observation.held_object:
                continue
            object_class = class_of_instance(instance_id)
            if object_class is None:
                continue
            instance_pixels = order[starts[index]:starts[index + 1]]
            lifted = box_of_pixels(instance_pixels, depth, observation.pose, intrinsics, self.min_pixels)
            if lifted is not None:
                box, pixels, point = lifted
                colour = None if rgb is None else colour_feature(rgb[instance_pixels])
                detections.append(Detection(object_class, box, 1.0, pixels, instance_id, point, colour))
        return detections
