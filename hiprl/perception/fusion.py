"""Tracking detections over time: merging each view's detections into the knowledge state.

A new detection joins a known record of the same class when their 3D IoU
exceeds `merge_iou` (the paper's 0.3) or, when `merge_overlap` is set, when
at least that share of the smaller box lies inside the larger (a partial view
of a cabinet inside the box fused from earlier views has a small IoU with
it); among several, the one of highest IoU. The record's box becomes the box
around both. When the detector knows instance ids, two records with
different ids never merge and the same id always does (its box is replaced,
not grown, when the object has moved away from where it was). Boxes are
padded to `min_extent` for the IoU, since a surface seen face-on is flat.

Without ids, a detector's false positives become records that the planner
must then visit. With `min_views` above 1, a detection that matches no record
is held as a candidate, not written, until detections in that many views
(calls of `integrate`) have matched it; it then becomes a record with the box
and score they add up to. Detections with ids are written at once: the id
already says they are real.

A receptacle record keeps the colour feature of the detection that showed the most
of it (EQA's "what color is the sofa?" reads it), and the agent's pose in the view
that made it a record (`seen_from`, when `integrate` is told the pose: it places a
record without an interaction pose in a room, hiprl.knowledge.rooms).

Each small object is assigned the receptacle that contains or supports it:
among known receptacles that can hold its class, the one whose box is
nearest its centre (0 inside), the smaller one on ties, within
`container_margin` metres.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace

import numpy as np

from hiprl.knowledge.records import Box3D
from hiprl.knowledge.state import DetectionsWriter, KnowledgeView
from hiprl.ontology import OPENABLE_CLASSES, can_contain
from hiprl.perception.detector import Detection
from hiprl.sim.types import AgentPose


@dataclass
class _Candidate:
    """A detection seen in fewer than `min_views` views: not yet a record."""

    object_class: str
    box: Box3D
    score: float
    views: int
    last_view: int
    instance_id: None = None  # candidates come only from detections without ids


@dataclass(frozen=True)
class FusionResult:
    new_objects: tuple[str, ...]
    new_receptacles: tuple[str, ...]
    updated: tuple[str, ...]


def _colour_of(detection: Detection) -> dict:
    """A record's colour fields from one detection (none where the view had no RGB)."""
    if detection.colour is None:
        return {}
    return {"colour": detection.colour, "colour_pixels": detection.pixels}


class DetectionFusion:
    """Owns the detections section: integrates each view's detections into it."""

    def __init__(self, view: KnowledgeView, writer: DetectionsWriter, merge_iou: float = 0.3,
                 min_extent: float = 0.05, container_margin: float = 0.3,
                 interaction_poses: Mapping[str, AgentPose] | None = None, merge_overlap: float | None = None,
                 min_views: int = 1):
        if not 0.0 <= merge_iou < 1.0:
            raise ValueError(f"merge_iou must be in [0, 1), got {merge_iou}")
        if merge_overlap is not None and not 0.0 < merge_overlap <= 1.0:
            raise ValueError(f"merge_overlap must be in (0, 1] or None, got {merge_overlap}")
        if min_views < 1:
            raise ValueError(f"min_views must be at least 1, got {min_views}")
        self.view = view
        self.writer = writer
        self.merge_iou = merge_iou
        self.merge_overlap = merge_overlap
        self.min_extent = min_extent
        self.container_margin = container_margin
        self.interaction_poses = dict(interaction_poses or {})
        self.min_views = min_views
        self._candidates: list[_Candidate] = []
        self._views = 0  # calls of integrate so far

    def _match(self, detection: Detection, records: Iterable) -> tuple[object | None, bool]:
        """The record a detection belongs to, and whether it has moved (same id, no overlap)."""
        box = detection.box.padded(self.min_extent)
        best, best_iou = None, -1.0
        for record in records:
            known = record.box.padded(self.min_extent)
            if record.instance_id is not None and detection.instance_id is not None:
                if record.instance_id == detection.instance_id:
                    return record, known.iou(box) == 0.0
                continue
            iou = known.iou(box)
            if iou > best_iou and (iou > self.merge_iou or self._mostly_inside(known, box)):
                best, best_iou = record, iou
        return best, False

    def _mostly_inside(self, a: Box3D, b: Box3D) -> bool:
        if self.merge_overlap is None:
            return False
        return a.intersection_volume(b) >= self.merge_overlap * min(a.volume, b.volume)

    def _confirmed(self, detection: Detection) -> Detection | None:
        """The detection to write as a new record (grown by the candidate it completes), or None
        while fewer than `min_views` views have seen it."""
        if self.min_views == 1 or detection.instance_id is not None:
            return detection
        same_class = [c for c in self._candidates if c.object_class == detection.object_class]
        candidate, _ = self._match(detection, same_class)
        if candidate is None:
            self._candidates.append(_Candidate(detection.object_class, detection.box, detection.score, 1, self._views))
            return None
        candidate.box, candidate.score = candidate.box.union(detection.box), max(candidate.score, detection.score)
        if candidate.last_view != self._views:  # two detections in one view are one sighting
            candidate.views, candidate.last_view = candidate.views + 1, self._views
        if candidate.views < self.min_views:
            return None
        self._candidates.remove(candidate)
        return replace(detection, box=candidate.box, score=candidate.score)

    def integrate(self, detections: Iterable[Detection], seen_from: AgentPose | None = None) -> FusionResult:
        """Merges one view's detections; `seen_from` is the agent's pose in that view."""
        detections = list(detections)
        self._views += 1
        new_objects, new_receptacles, updated = [], [], []
        # Receptacles first, so that objects seen in this same view find their container.
        for detection in (d for d in detections if d.is_receptacle):
            same_class = [k.record for k in self.view.receptacles()
                          if k.receptacle_class == detection.object_class]
            record, _ = self._match(detection, same_class)
            if record is None:
                detection = self._confirmed(detection)
                if detection is None:
                    continue
                pose = self.interaction_poses.get(detection.instance_id) if detection.instance_id else None
                new_receptacles.append(self.writer.add_receptacle(
                    detection.object_class, detection.box, detection.score, detection.instance_id,
                    openable=detection.object_class in OPENABLE_CLASSES, interaction_pose=pose,
                    seen_from=seen_from, **_colour_of(detection)))
            else:
                closer_look = detection.colour is not None and detection.pixels > record.colour_pixels
                self.writer.update_receptacle(record.record_id, box=record.box.union(detection.box),
                                              score=max(record.score, detection.score),
                                              **(_colour_of(detection) if closer_look else {}))
                updated.append(record.record_id)
        receptacles = [k.record for k in self.view.receptacles()]
        for detection in (d for d in detections if not d.is_receptacle):
            same_class = [k.record for k in self.view.objects()
                          if k.object_class == detection.object_class and not k.held]
            record, moved = self._match(detection, same_class)
            if record is None:
                detection = self._confirmed(detection)
                if detection is None:
                    continue
                container = self.container_of(detection.object_class, detection.box, receptacles)
                new_objects.append(self.writer.add_object(detection.object_class, detection.box, detection.score,
                                                          detection.instance_id, container))
            else:
                box = detection.box if moved else record.box.union(detection.box)
                self.writer.update_object(record.record_id, box=box, score=max(record.score, detection.score),
                                          container=self.container_of(record.object_class, box, receptacles))
                updated.append(record.record_id)
        return FusionResult(tuple(new_objects), tuple(new_receptacles), tuple(updated))

    def container_of(self, object_class: str, box: Box3D, receptacles) -> str | None:
        centre = np.asarray(box.centre)
        bottom = np.array([centre[0], box.min[1], centre[2]])
        best, best_key = None, (self.container_margin, np.inf)
        for record in receptacles:
            if not can_contain(record.receptacle_class, object_class):
                continue
            # Resting on a surface puts the object's bottom at the box's top, its centre above it.
            distance = min(record.box.distance_to(centre), record.box.distance_to(bottom))
            key = (distance, record.box.volume)
            if key <= best_key:
                best, best_key = record.record_id, key
        return best
