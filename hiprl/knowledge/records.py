"""The immutable values the knowledge state holds and hands out."""

from __future__ import annotations

import math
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

    # The methods below are on three floats each, called some 10^5 times an episode by fusion
    # and the object map: they use plain float arithmetic, in the operation order of the numpy
    # expressions they replace (np.maximum(a, b) is max(b, a): b unless a > b), so every result is
    # the same float (tests/knowledge/test_records.py).

    @property
    def centre(self) -> tuple[float, float, float]:
        (x0, y0, z0), (x1, y1, z1) = self.min, self.max
        return (x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2

    @property
    def size(self) -> tuple[float, float, float]:
        (x0, y0, z0), (x1, y1, z1) = self.min, self.max
        return x1 - x0, y1 - y0, z1 - z0

    @property
    def volume(self) -> float:
        (x0, y0, z0), (x1, y1, z1) = self.min, self.max
        return _positive(x1 - x0) * _positive(y1 - y0) * _positive(z1 - z0)

    def padded(self, min_extent: float) -> Box3D:
        """The box grown symmetrically so that no side is shorter than `min_extent`
        (a face seen straight on has no depth; IoU needs volume)."""
        grow = [_positive(min_extent - (high - low)) / 2 for low, high in zip(self.min, self.max)]
        return Box3D(tuple(low - g for low, g in zip(self.min, grow)),
                     tuple(high + g for high, g in zip(self.max, grow)))

    def union(self, other: Box3D) -> Box3D:
        return Box3D(tuple(min(b, a) for a, b in zip(self.min, other.min)),
                     tuple(max(b, a) for a, b in zip(self.max, other.max)))

    def intersection_volume(self, other: Box3D) -> float:
        volume = 1.0
        for low_a, low_b, high_a, high_b in zip(self.min, other.min, self.max, other.max):
            high = min(high_b, high_a)
            low = max(low_b, low_a)
            volume *= _positive(high - low)
        return volume

    def iou(self, other: Box3D) -> float:
        inter = self.intersection_volume(other)
        union = self.volume + other.volume - inter
        return inter / union if union > 0 else 0.0

    def distance_to(self, point) -> float:
        """Euclidean distance from a point to the box (0 inside)."""
        squares = 0.0
        for low, high, p in zip(self.min, self.max, (float(v) for v in point)):
            below, above = low - p, p - high
            gap = _positive(max(above, below))
            squares += gap * gap
        return math.sqrt(squares)


def _positive(value: float) -> float:
    """np.maximum(value, 0.0)."""
    return max(0.0, value)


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
