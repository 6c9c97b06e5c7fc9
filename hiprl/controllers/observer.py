"""Running the Object Detector on the current view: the paper runs it after
navigation finishes and at the Scanner's stops, not at every step."""

from __future__ import annotations

import numpy as np

from hiprl.controllers.acting import Actor
from hiprl.controllers.navigator import Navigator
from hiprl.knowledge import Box3D
from hiprl.perception import Detection, DetectionFusion, Detector, FusionResult
from hiprl.perception.geometry import project


class Observer:
    """Renders what the detector and the agent's depth need, detects, and hands the view to
    the detections section (through its fusion) and to the Navigator's map.

    It keeps the detections of the last view, so that an interaction can name its target the
    way AI2-THOR's image-point interactions do: by a point the detector put on it.
    """

    def __init__(self, actor: Actor, detector: Detector, fusion: DetectionFusion, navigator: Navigator,
                 min_target_overlap: float = 0.5, extra_modalities: tuple[str, ...] = ()):
        if not 0.0 < min_target_overlap <= 1.0:
            raise ValueError(f"min_target_overlap must be in (0, 1], got {min_target_overlap}")
        self.actor = actor
        self.detector = detector
        self.fusion = fusion
        self.navigator = navigator
        self.min_target_overlap = min_target_overlap
        # What a look renders: the detector's and the map's needs, and what else the agent reads
        # off its views (`extra_modalities`: RGB for EQA's colours).
        self.modalities = tuple(dict.fromkeys(tuple(detector.modalities) + tuple(navigator.depth.depth_modalities)
                                              + tuple(extra_modalities)))
        self.calls = 0
        self._view: tuple[int, list[Detection]] | None = None  # (actor steps when seen, its detections)

    def look(self) -> FusionResult:
        observation = self.actor.observe(self.modalities)
        self.calls += 1
        with self.actor.timed("detection"):
            detections = self.detector.detect(observation, self.navigator.intrinsics)
            result = self.fusion.integrate(detections, seen_from=self.actor.pose)
        self._view = (self.actor.steps, detections)
        with self.actor.timed("mapping"):
            self.navigator.observe(observation)
        return result

    def detections_in_view(self) -> list[Detection] | None:
        """The last look's detections while no action has been taken since it, else None."""
        if self._view is None or self._view[0] != self.actor.steps:
            return None
        return list(self._view[1])

    def point_at(self, object_class: str, box: Box3D) -> tuple[float, float] | None:
        """The image point of the current view's detection of a believed object (class and
        world box): the detection of that class with the largest share of its box inside
        `box`, at least `min_target_overlap`, else the one whose point falls in the box's
        image rectangle (`_in_projection`); None when the view shows none. Looks again
        (a free render) when an action has been taken since the last look."""
        if self._view is None or self._view[0] != self.actor.steps:
            self.look()
        extent = self.fusion.min_extent
        believed = box.padded(extent)
        best, best_overlap = None, self.min_target_overlap
        for detection in self._view[1]:
            if detection.object_class != object_class or detection.point is None:
                continue
            seen = detection.box.padded(extent)
            overlap = seen.intersection_volume(believed) / seen.volume
            if overlap >= best_overlap:
                best, best_overlap = detection, overlap
        if best is None:
            best = self._in_projection(object_class, box)
        return best.point if best is not None else None

    def _in_projection(self, object_class: str, box: Box3D) -> Detection | None:
        """The detection of `object_class` whose point lies inside the image rectangle of the
        believed box, nearest the box's projected centre. Depth errors move points along
        the viewing rays, which stretches lifted boxes in 3D but not in the image."""
        intrinsics = self.navigator.intrinsics
        width, height = 2 * intrinsics[2], 2 * intrinsics[3]
        corners = np.array([[x, y, z] for x in (box.min[0], box.max[0]) for y in (box.min[1], box.max[1])
                            for z in (box.min[2], box.max[2])])
        pose = self.actor.pose
        rows, cols, depth = project(corners, pose, intrinsics)
        if (depth <= 0.05).any():
            return None
        top, bottom = rows.min() / height, (rows.max() + 1) / height
        left, right = cols.min() / width, (cols.max() + 1) / width
        centre_rows, centre_cols, _ = project(np.array([box.centre]), pose, intrinsics)
        centre = ((centre_cols[0] + 0.5) / width, (centre_rows[0] + 0.5) / height)
        best, best_distance = None, np.inf
        for detection in self._view[1]:
            if detection.object_class != object_class or detection.point is None:
                continue
            x, y = detection.point
            if left <= x <= right and top <= y <= bottom:
                distance = np.hypot(x - centre[0], y - centre[1])
                if distance < best_distance:
                    best, best_distance = detection, distance
        return best
