"""Seeded placement of the 13 IQUAD small object classes and of the agent; pure numpy.

Each episode draws 0..3 instances of every class (uniformly), and puts each into
a uniformly drawn receptacle that can hold the class (hiprl.ontology.can_contain)
and still has a free slot, on a uniformly drawn free slot. A class whose
instances found no free slot would get fewer (it never happened in 300 episodes
of each of the 30 rooms). Everything is a function of (room, seed). Long
objects lie broadside to their receptacle's opening pose.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass

import numpy as np

from hiprl.ontology import SMALL_OBJECT_CLASSES, can_contain
from hiprl.sim.layout import RoomLayout
from hiprl.sim.types import HORIZONS, AgentPose

MAX_PER_CLASS = 3

#: Full extents (length along the object's own x, height, width) of each class, metres.
OBJECT_SIZES: dict[str, tuple[float, float, float]] = {
    "Spoon": (0.17, 0.03, 0.05),
    "Fork": (0.18, 0.03, 0.05),
    "Knife": (0.2, 0.03, 0.045),
    "Plate": (0.19, 0.025, 0.19),
    "Egg": (0.05, 0.065, 0.05),
    "Tomato": (0.08, 0.07, 0.08),
    "Bowl": (0.15, 0.07, 0.15),
    "Lettuce": (0.16, 0.15, 0.16),
    "Apple": (0.085, 0.085, 0.085),
    "Container": (0.15, 0.09, 0.11),
    "Bread": (0.2, 0.11, 0.12),
    "Mug": (0.11, 0.1, 0.085),
    "Potato": (0.11, 0.065, 0.075),
}


@dataclass(frozen=True)
class SpawnedObject:
    object_id: str  # e.g. "Mug|1"
    object_type: str  # one of hiprl.ontology.SMALL_OBJECT_CLASSES
    parent: str  # receptacle object_id
    position: tuple[float, float, float]  # centre of the object's box, world frame
    rotation: int = 0  # heading of the object's long axis, degrees (0: along x)
    slot: int = 0  # index into the parent's slots

    @property
    def size(self) -> tuple[float, float, float]:
        """Full extents along world x, y, z."""
        length, height, width = OBJECT_SIZES[self.object_type]
        return (width, height, length) if self.rotation % 180 else (length, height, width)


def _rng(layout: RoomLayout, seed: int, stream: int) -> np.random.Generator:
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return np.random.default_rng([int(seed), zlib.crc32(layout.scene.encode()), stream])


def spawn_objects(layout: RoomLayout, seed: int) -> tuple[SpawnedObject, ...]:
    """The small objects of episode `seed` in this room, each on a free slot of a receptacle that can hold it."""
    rng = _rng(layout, seed, 0)
    counts = rng.integers(0, MAX_PER_CLASS + 1, size=len(SMALL_OBJECT_CLASSES))
    free = {r.object_id: list(range(r.capacity)) for r in layout.receptacles}
    spawned = []
    for object_type, count in zip(SMALL_OBJECT_CLASSES, counts):
        for number in range(1, int(count) + 1):
            options = [r for r in layout.receptacles if free[r.object_id] and can_contain(r.object_type, object_type)]
            if not options:
                break
            receptacle = options[int(rng.integers(len(options)))]
            slots = free[receptacle.object_id]
            slot = slots.pop(int(rng.integers(len(slots))))
            x, y, z = receptacle.slots[slot]
            # long things lie broadside to the opening pose, so they are seen from it
            rotation = 90 if receptacle.opening_pose.rotation in (90, 270) else 0
            height = OBJECT_SIZES[object_type][1]
            spawned.append(SpawnedObject(f"{object_type}|{number}", object_type, receptacle.object_id,
                                         (x, y + height / 2, z), rotation, slot))
    return tuple(spawned)


def start_pose(layout: RoomLayout, seed: int, horizon: int = 0) -> AgentPose:
    """A seeded reachable start: a uniformly drawn floor cell and heading, at the given horizon."""
    if horizon not in HORIZONS:
        raise ValueError(f"horizon must be one of {HORIZONS}, got {horizon!r}")
    rng = _rng(layout, seed, 1)
    x, z = layout.floor[int(rng.integers(len(layout.floor)))]
    return AgentPose(float(x), float(z), int(rng.integers(4)) * 90, horizon)
