"""The immutable values the knowledge state holds and hands out."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiprl.sim.types import AgentPose


@dataclass(frozen=True)
class Box3D:
    """An axis-aligned box in the world frame (x, y, z metres)."""

    min: tuple[float, float, float]
    max: tuple[float, float, float]

    @classmethod
    def around(cls, points: np.ndarray) -> Box3D:
        points = np.asarray(points, dtype=float)
        return cls(tuple(points.min(axis=0).tolist()), tuple(points.max(axis=0).tolist()))

    @classmethod
    def from_centre(cls, centre, size) -> Box3D:
        centre, half = np.asarray(centre, dtype=float), np.asarray(size, dtype=float) / 2
        return cls(tuple((centre - half).tolist()), tuple((centre + half).tolist()))

    @property
    def centre(self) -> tuple[float, float, float]:
        return tuple(((np.asarray(self.min) + np.asarray(self.max)) / 2).tolist())

    @property
    def size(self) -> tuple[float, float, float]:
        return tuple((np.asarray(self.max) - np.asarray(self.min)).tolist())

    @property
    def volume(self) -> float:
        return float(np.prod(np.maximum(np.asarray(self.max) - np.asarray(self.min), 0.0)))

    def padded(self, min_extent: float) -> Box3D:
        """The box grown symmetrically so that no side is shorter than `min_extent`
        (a face seen straight on has no depth; IoU needs volume)."""
        low, high = np.asarray(self.min), np.asarray(self.max)
        grow = np.maximum(min_extent - (high - low), 0.0) / 2
        return Box3D(tuple((low - grow).tolist()), tuple((high + grow).tolist()))

    def union(self, other: Box3D) -> Box3D:
        return Box3D(tuple(np.minimum(self.min, other.min).tolist()), tuple(np.maximum(self.max, other.max).tolist()))

    def intersection_volume(self, other: Box3D) -> float:
        overlap = np.minimum(self.max, other.max) - np.maximum(self.min, other.min)
        return float(np.prod(np.maximum(overlap, 0.0)))

    def iou(self, other: Box3D) -> float:
        inter = self.intersection_volume(other)
        union = self.volume + other.volume - inter
        return inter / union if union > 0 else 0.0

    def distance_to(self, point) -> float:
        """Euclidean distance from a point to the box (0 inside)."""
        point = np.asarray(point, dtype=float)
        gap = np.maximum(np.maximum(np.asarray(self.min) - point, point - np.asarray(self.max)), 0.0)
        return float(np.linalg.norm(gap))


@dataclass(frozen=True)
class ObjectRecord:
    """A small object the Object Detector has seen.

    `instance_id` is the simulator's id when the detector knows it (GT
    perception does); interactions use it. `container` is the record id of the
    receptacle the detector found it in or on, None when it could not tell.
    """

    record_id: str
    object_class: str  # IQUAD small-object class
    box: Box3D
    score: float
    instance_id: str | None
    container: str | None


@dataclass(frozen=True)
class ReceptacleRecord:
    """A receptacle the Object Detector has seen (or, for the oracle, was given).

    `interaction_pose` is where the agent stands to open it or reach into it (or, for EQA's
    furniture and doorways, to look at or through it). `colour` is the colour feature
    (hiprl.perception.colour) of its pixels in the view that showed the most of them,
    `colour_pixels` of them; None where no view carried RGB. `seen_from` is the agent's
    pose in the view that made it a record (None where it was given, not seen): the line
    of sight from there places it in a room when no interaction pose does.
    """

    record_id: str
    receptacle_class: str  # a receptacle class of the scene's vocabulary
    box: Box3D
    score: float
    instance_id: str | None
    openable: bool
    interaction_pose: AgentPose | None
    colour: tuple[float, ...] | None = None
    colour_pixels: int = 0
    seen_from: AgentPose | None = None


@dataclass(frozen=True)
class ReceptacleStatus:
    """What interacting with a receptacle has established."""

    checked: bool = False
    opened: bool = False
    full: bool = False
    unreachable: bool = False  # the agent tried and could not get to or act on it


@dataclass(frozen=True)
class KnownObject:
    """A small object as the controllers see it: what was detected, where it is now."""

    record: ObjectRecord
    container: str | None  # receptacle record id; None when held or not known
    held: bool

    @property
    def record_id(self) -> str:
        return self.record.record_id

    @property
    def object_class(self) -> str:
        return self.record.object_class


@dataclass(frozen=True)
class KnownReceptacle:
    record: ReceptacleRecord
    status: ReceptacleStatus

    @property
    def record_id(self) -> str:
        return self.record.record_id

    @property
    def receptacle_class(self) -> str:
        return self.record.receptacle_class


@dataclass(frozen=True)
class Goal:
    """The task, in the terms the goal templates and the Answerer use.

    `template` names a goal template (iqa_existence, iqa_counting,
    iqa_contains, vsp, eqa); `receptacle_class` is None for whole-room questions.
    For EQA, `object_class` is the class the question is about (a piece of furniture),
    `asks` what the Answerer reads off it (location, color, color_room or relate) and
    `room` the room type the question names (color_room, relate; else None) and
    `relation` the preposition a relate question asks with ("next to", "on", "below",
    "above" or "under"; else None).
    """

    template: str
    object_class: str
    receptacle_class: str | None = None
    asks: str | None = None
    room: str | None = None
    relation: str | None = None
