"""Seeded placement of the 13 IQUAD small object classes and of the agent; pure numpy.

Each episode draws 0..3 instances of every class (uniformly), and puts each into
a uniformly drawn receptacle that can hold the class (hiprl.ontology.can_contain)
and still has a free slot, on a uniformly drawn free slot. A class whose
instances found no free slot would get fewer (it never happened in 300 episodes
of each of the 30 rooms). Everything is a function of (room, seed). Long
objects lie broadside to their receptacle's opening pose.

With a size variation v (the simulator's varied appearance uses SIZE_VARIATION), every
object is `scale` times its class size, drawn from (room, seed, object id) in [1, 1 + v],
but never larger than fits its slot: inside the room's walls and its receptacle's shell,
within its half of the gap to every neighbouring slot, and clear of the other receptacles.
An object that does not fit even at its class size (the data's receptacles are tight, and
slots sit 5 cm from the walls) keeps its class size. Instances are never smaller than their
class: the layout's slots are those from which a class-size object is seen, and smaller ones
drop out of sight (benchmarks/sim/appearance.md). Placement is the same whatever v, so tasks
drawn without it agree.
"""

from __future__ import annotations

import math
import zlib
from dataclasses import dataclass

import numpy as np

from hiprl.ontology import SMALL_OBJECT_CLASSES, can_contain
from hiprl.sim.layout import (
    DIRECTIONS,
    FRIDGE_SHELVES,
    OPEN_SURFACES,
    OPEN_TOPPED,
    WALL,
    ReceptacleSpec,
    RoomLayout,
)
from hiprl.sim.types import HORIZONS, AgentPose

MAX_PER_CLASS = 3
SIZE_VARIATION = 0.15  # at most this much larger than the class size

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
    scale: float = 1.0  # size relative to the class's OBJECT_SIZES

    @property
    def size(self) -> tuple[float, float, float]:
        """Full extents along world x, y, z."""
        return object_extents(self.object_type, self.rotation, self.scale)


def object_extents(object_type: str, rotation: int, scale: float = 1.0) -> tuple[float, float, float]:
    """Full extents along world x, y, z of an object of the class lying at `rotation`."""
    length, height, width = (scale * v for v in OBJECT_SIZES[object_type])
    return (width, height, length) if rotation % 180 else (length, height, width)


def _rng(layout: RoomLayout, seed: int, *stream: int) -> np.random.Generator:
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return np.random.default_rng([int(seed), zlib.crc32(layout.scene.encode()), *stream])


def spawn_objects(layout: RoomLayout, seed: int, size_variation: float = 0.0) -> tuple[SpawnedObject, ...]:
    """The small objects of episode `seed` in this room, each on a free slot of a receptacle that can hold it,
    each up to `1 + size_variation` times its class size where it fits."""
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
            object_id = f"{object_type}|{number}"
            scale = 1.0
            if size_variation:
                fitting = _largest_fitting_scale(layout, receptacle, slot, object_extents(object_type, rotation))
                largest = min(1 + size_variation, max(1.0, float(fitting)))
                scale += _rng(layout, seed, 2, zlib.crc32(object_id.encode())).random() * (largest - 1)
            height = OBJECT_SIZES[object_type][1] * scale
            spawned.append(SpawnedObject(object_id, object_type, receptacle.object_id,
                                         (x, y + height / 2, z), rotation, slot, scale))
    return tuple(spawned)


def _largest_fitting_scale(layout: RoomLayout, receptacle: ReceptacleSpec, slot_index: int,
                           extents: tuple[float, float, float]) -> float:
    """The largest scale of an object of these class extents (world x, y, z), standing on this slot,
    that keeps it inside the room's walls and its receptacle's shell (under the top or the fridge
    shelf above it), within its half of the gap to every neighbouring slot, and clear of every
    other receptacle's box (some boxes of the data overlap, e.g. a cabinet hung over a fridge)."""
    half = np.array(extents) / 2
    slot = np.array(receptacle.slots[slot_index])
    lo, hi = np.array(receptacle.box_min), np.array(receptacle.box_max)
    x0, z0, x1, z1 = layout.bounds
    limits = [min(slot[0] - x0, x1 - slot[0]) / half[0], min(slot[2] - z0, z1 - slot[2]) / half[2]]
    for other in receptacle.slots:
        gap = np.abs(np.array(other) - slot)
        if gap[1] < 1e-6 and gap.any():
            limits.append(max(gap[0], gap[2]) / 2 / max(half[0], half[2]))
    kind = receptacle.object_type
    others = [other for other in layout.receptacles if other is not receptacle
              and not (kind == "Sink" and other.object_type == "CounterTop")]  # sinks are cut from counters
    if others:
        centre = np.array([other.center for other in others])
        other_half = np.array([other.size for other in others]) / 2
        # clear of a box if apart from it along x or z, or if it starts above the object's top
        apart = (np.abs(slot - centre) - other_half) / half
        apart[:, 1] = (centre[:, 1] - other_half[:, 1] - slot[1]) / (2 * half[1])
        clear = np.maximum(apart.max(axis=1), 0.0)
        wholly_below = centre[:, 1] + other_half[:, 1] <= slot[1] + 1e-3
        limits.append(float(clear[~wholly_below].min(initial=math.inf)))
    if kind in OPEN_SURFACES:
        return min(limits)
    # walled receptacles: shells WALL thick; a drawer's tray sides stand a wall further in
    wall = np.array([WALL, 0.0, WALL])
    if kind == "Drawer":
        lateral = 2 if DIRECTIONS[receptacle.facing][0] else 0
        wall[lateral] = 2 * WALL
    for axis in (0, 2):
        room = min(slot[axis] - lo[axis] - wall[axis], hi[axis] - wall[axis] - slot[axis])
        limits.append(room / half[axis])
    if kind not in OPEN_TOPPED:  # closed above by its top, or by a fridge's next shelf
        ceiling = hi[1] - WALL
        if kind == "Fridge":
            ceiling = min([ceiling] + [lo[1] + level - WALL for level in FRIDGE_SHELVES if lo[1] + level > slot[1] + 1e-6])
        limits.append((ceiling - slot[1]) / (2 * half[1]))
    return min(limits)


def start_pose(layout: RoomLayout, seed: int, horizon: int = 0) -> AgentPose:
    """A seeded reachable start: a uniformly drawn floor cell and heading, at the given horizon."""
    if horizon not in HORIZONS:
        raise ValueError(f"horizon must be one of {HORIZONS}, got {horizon!r}")
    rng = _rng(layout, seed, 1)
    x, z = layout.floor[int(rng.integers(len(layout.floor)))]
    return AgentPose(float(x), float(z), int(rng.integers(4)) * 90, horizon)
