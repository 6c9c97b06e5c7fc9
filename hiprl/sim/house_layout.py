"""Multi-room houses for EQA as pure data: rooms, doorways, large objects, reachable floor, receptacles.

EQA V1 ran in SUNCG houses, which are no longer distributed, so houses are generated here,
each a function of its split and index alone (house n of a split is always the same house):
TRAIN_HOUSES training houses and UNSEEN_HOUSES unseen ones, EQA V1's 648 and 68. A house is
named `house-<split>-<index>` (e.g. "house-train-12"), its `scene`.

- Rooms: 2 to 8 of EQA's room types, rectangles on the agent's 0.25 m grid tiling the house's
  rectangle (a treemap: the room list is split in two halves of about equal target area, the
  rectangle cut across its longer side in that ratio, and so on), every side at least
  MIN_ROOM_SIDE. Every house has a living room and a kitchen, from 3 rooms a bathroom, from 4
  a bedroom; the rest are drawn by ROOM_WEIGHTS.
- Walls stand on the rooms' boundaries (WALL_THICKNESS thick, centred on the grid line between
  two rows of cells). Doorways (DOOR_WIDTH wide) join rooms that share at least 1.5 m of wall:
  a seeded spanning tree of those pairs, so every room is reachable, and a few more
  (EXTRA_DOOR_PROBABILITY, never into a bathroom, garage or balcony) for loops. The grid cells
  in a doorway's opening are reachable floor, so MoveAhead walks through it.
- Large objects of EQA V1's classes (its SUNCG class names: refrigerator, not fridge), placed by
  room type: each entry of ROOM_FURNITURE (class, probability, most instances) is drawn in
  turn, so the classes a room type holds and how often follow EQA's obj_counts_by_room.json
  in order (the probabilities are ours). An object stands with its back to a wall facing into
  the room ("wall"), anywhere in the room ("free"), or, for chairs, at a side of the room's
  table facing it. Each is up to 10% off its class size per axis and has one of its class's
  colours (CLASS_COLOURS), named by EQA's colour vocabulary (the 11 basic colour terms, fixed
  RGB in COLOUR_RGB). A placement is kept only if it overlaps no other object, keeps the space
  before every doorway clear, leaves the room's reachable floor in one piece with its doorways,
  and leaves every object of the room seen from some reachable pose; an object that finds no
  such place after PLACEMENT_TRIES candidates is left out.
- Things on furniture (EQA's "on" and "above"): once every room is furnished, a second pass with
  its own random stream gives some pieces of furniture (SUPPORT_CHANCES, by class) a smaller
  thing (THINGS_ON_FURNITURE) standing on its top, or hung on the wall over it, ON_WALL_GAP above
  its top: never both, so that each has at most one thing on or over it. Their
  sizes are their class's scaled by SMALL_SIZES (a tabletop set, a bookshelf speaker, a potted
  plant), never wider or deeper than the furniture under them; a hung thing keeps its back to the
  wall. They take no floor, so the floor and the furniture on it are the same with or without
  them, and they are kept only where some reachable pose of their room sees them. Each is listed
  after the floor's objects, with `support`, the object it stands on or hangs over.
- Reachable floor: the cells inside the rooms and in the doorways, except those within
  FLOOR_CLEARANCE of an object's footprint (as in the kitchens), so objects never overlap it.
- Door frames: each doorway is framed (two jambs and a lintel, `door_frame_parts`) so that it is
  a thing an agent can see and name ("doorway|k", k from 1 in `doorways` order), as EQA's
  planner goal looks through doorways. The frame stands out of the wall into both rooms, inside
  the floor kept clear before every doorway, and off every reachable cell.
- Receptacles: the planning agent treats every landmark as a non-openable receptacle, so
  `receptacles` lists the objects (in `objects` order) and then the door frames, each with the
  pose to look at it from (`opening_pose`): an object's is one of its viewing poses (the view
  rule below), level if any is (most objects are low enough to be seen only looking down), and
  of those the nearest its front; a doorway's is the middle cell of its opening, level, facing
  into rooms[1].

Distances count AI2-THOR actions (MoveAhead 0.25 m, 90 degree turns, 30 degree LookUp/LookDown)
from a pose to the nearest pose that sees an object: from a reachable cell of its room within
VIEW_DISTANCE of its footprint, its centre within VIEW_MARGIN of the image's half-size
(square images). Occlusion by other objects is not considered; walls cannot occlude, rooms
being convex. EQA episodes start EQA_START_ACTIONS actions from their subject
(`start_pose_near`).
"""

from __future__ import annotations

import colorsys
import functools
import math
import re
import zlib
from collections import deque
from dataclasses import dataclass

import numpy as np

from hiprl.ontology import DOORWAY, EQA_OBJECT_CLASSES
from hiprl.sim.layout import DIRECTIONS, ReceptacleSpec, RoomLayout, connected_components
from hiprl.sim.types import CAMERA_HEIGHT, FIELD_OF_VIEW, GRID_SIZE, HORIZONS, AgentPose, ObjectState

TRAIN_HOUSES = 648  # EQA V1's training houses
UNSEEN_HOUSES = 68  # EQA V1's validation houses, unseen in training
HOUSE_SPLITS: dict[str, int] = {"train": TRAIN_HOUSES, "unseen": UNSEEN_HOUSES}
MIN_ROOMS, MAX_ROOMS = 2, 8

ROOM_TYPES: tuple[str, ...] = ("living room", "kitchen", "dining room", "bedroom", "bathroom", "office",
                               "garage", "gym", "balcony")
#: the room types every house of at least this many rooms has, in this order
REQUIRED_ROOMS: tuple[tuple[str, int], ...] = (("living room", 2), ("kitchen", 2), ("bathroom", 3), ("bedroom", 4))
#: how the other rooms are drawn; bedrooms and bathrooms may repeat, other types come at most once
ROOM_WEIGHTS: dict[str, float] = {"bedroom": 0.32, "bathroom": 0.14, "dining room": 0.16, "office": 0.1,
                                  "garage": 0.1, "gym": 0.09, "balcony": 0.09}
REPEATABLE_ROOMS = ("bedroom", "bathroom")
#: target floor area of each room type, square metres (drawn 15% either way)
ROOM_AREAS: dict[str, float] = {"living room": 20.0, "kitchen": 12.0, "dining room": 13.0, "bedroom": 13.0,
                                "bathroom": 6.5, "office": 9.0, "garage": 24.0, "gym": 14.0, "balcony": 6.5}
DEAD_END_ROOMS = ("bathroom", "garage", "balcony")  # one doorway only
MIN_ROOM_SIDE = 8  # grid cells (2 m)
HOUSE_ASPECT = (0.7, 1.4)  # width / depth of the house's rectangle

WALL_THICKNESS = 0.1
DOOR_WIDTH = 1.0  # the opening; the 3 grid cells inside it are reachable
DOOR_HEIGHT = 2.1
DOOR_FRAME_WIDTH = 0.1  # metres: each jamb and the lintel, centred on the opening's edge
DOOR_FRAME_PROUD = 0.02  # metres the frame stands out of the wall on either side, to be seen from both rooms
DOOR_FRAME_RGB = (0.3, 0.18, 0.1)  # dark wood, unlike any wall
DOOR_MARGIN = 3  # grid cells: a doorway's centre keeps this far from the ends of the shared wall
DOOR_APPROACH = 0.9  # metres before a doorway, on both sides, kept clear of objects
EXTRA_DOOR_PROBABILITY = 0.25
FLOOR_CLEARANCE = 0.2  # metres between an object's footprint and the nearest reachable cell
OBJECT_GAP = 0.05  # metres between two objects' footprints (chairs at a table excepted)
WALL_GAP = 0.02  # metres between a wall and the back of an object against it
PLACEMENT_TRIES = 40
SIZE_JITTER = 0.1
VIEW_DISTANCE = 1.5  # metres, floor plane, from the agent to the nearest point of the footprint
VIEW_MARGIN = 0.8  # the centre must project inside this fraction of the image's half-size
EQA_START_ACTIONS = 10

#: EQA's colour names (the 11 basic colour terms) and the RGB they are drawn in
COLOUR_RGB: dict[str, tuple[float, float, float]] = {
    "black": (0.08, 0.08, 0.08), "white": (0.93, 0.93, 0.91), "grey": (0.5, 0.5, 0.5),
    "brown": (0.42, 0.25, 0.12), "red": (0.78, 0.1, 0.1), "orange": (0.95, 0.5, 0.08),
    "yellow": (0.95, 0.85, 0.15), "green": (0.15, 0.55, 0.2), "blue": (0.15, 0.3, 0.8),
    "purple": (0.48, 0.2, 0.62), "pink": (0.95, 0.55, 0.7),
}
COLOURS: tuple[str, ...] = tuple(COLOUR_RGB)
_APPLIANCE = ("white", "grey", "black")
_WOOD = ("brown", "white", "black", "grey")
_UPHOLSTERY = COLOURS

#: class -> (lateral width, depth, height) in metres, the front facing into the room
OBJECT_SIZES: dict[str, tuple[float, float, float]] = {
    "sofa": (2.0, 0.9, 0.85), "ottoman": (0.6, 0.6, 0.45), "bed": (1.6, 2.1, 1.0),
    "piano": (1.5, 0.6, 1.25), "television": (1.1, 0.35, 1.3), "tv_stand": (1.4, 0.45, 0.5),
    "refrigerator": (0.8, 0.75, 1.8), "dishwasher": (0.6, 0.6, 0.85), "range_oven": (0.75, 0.65, 0.92),
    "table": (1.4, 0.9, 0.75), "chair": (0.5, 0.5, 0.9), "sink": (0.6, 0.5, 0.95),
    "toilet": (0.45, 0.7, 0.8), "bathtub": (1.7, 0.75, 0.6), "shower": (0.9, 0.9, 2.0),
    "dresser": (1.2, 0.5, 0.85), "desk": (1.3, 0.65, 0.76), "bookshelf": (0.9, 0.35, 1.9),
    "wardrobe_cabinet": (1.2, 0.6, 2.0), "washer": (0.6, 0.6, 0.85), "fireplace": (1.5, 0.45, 1.1),
    "gym_equipment": (0.8, 1.8, 1.4), "car": (1.8, 4.3, 1.45), "plant": (0.5, 0.5, 1.1),
    "loudspeaker": (0.3, 0.3, 1.0), "dressing_table": (1.0, 0.45, 1.5), "shoes_cabinet": (0.9, 0.35, 0.9),
    "towel_rack": (0.7, 0.2, 1.0), "water_dispenser": (0.35, 0.35, 1.35),
}
OBJECT_CLASSES: tuple[str, ...] = EQA_OBJECT_CLASSES  # the shared vocabulary's; OBJECT_SIZES lists them in order
FREE_STANDING = ("table", "ottoman")  # placed anywhere in the room; chairs go to a table; the rest against a wall
CLASS_COLOURS: dict[str, tuple[str, ...]] = {
    "sofa": _UPHOLSTERY, "ottoman": _UPHOLSTERY, "bed": _UPHOLSTERY, "chair": _UPHOLSTERY, "car": COLOURS,
    "piano": ("black", "white", "brown", "red"), "television": ("black", "grey", "white", "red", "blue"),
    "refrigerator": _APPLIANCE + ("red", "blue"), "dishwasher": _APPLIANCE, "range_oven": _APPLIANCE,
    "washer": _APPLIANCE + ("blue",), "sink": _APPLIANCE + ("blue",), "toilet": _APPLIANCE + ("pink",),
    "bathtub": _APPLIANCE + ("pink", "blue"), "shower": _APPLIANCE + ("blue", "green"),
    "table": _WOOD + ("red", "green"), "tv_stand": _WOOD, "dresser": _WOOD + ("pink", "blue"), "desk": _WOOD,
    "bookshelf": _WOOD + ("yellow",), "wardrobe_cabinet": _WOOD + ("pink", "purple"), "shoes_cabinet": _WOOD,
    "dressing_table": _WOOD + ("pink", "purple"), "fireplace": ("white", "grey", "brown", "red", "black"),
    "gym_equipment": ("black", "grey", "red", "blue", "orange"), "plant": ("brown", "white", "grey", "black"),
    "loudspeaker": ("black", "grey", "white", "brown"), "towel_rack": _APPLIANCE + ("brown",),
    "water_dispenser": ("white", "blue", "grey"),
}
#: room type -> (class, probability, most instances), drawn in this order (large things first)
ROOM_FURNITURE: dict[str, tuple[tuple[str, float, int], ...]] = {
    "living room": (("sofa", 0.9, 1), ("table", 0.8, 1), ("television", 0.7, 1), ("piano", 0.15, 1),
                    ("fireplace", 0.25, 1), ("tv_stand", 0.4, 1), ("bookshelf", 0.2, 1), ("ottoman", 0.4, 2),
                    ("chair", 0.6, 2), ("loudspeaker", 0.3, 2), ("plant", 0.6, 2), ("dresser", 0.05, 1)),
    "kitchen": (("refrigerator", 0.95, 1), ("range_oven", 0.8, 1), ("sink", 0.9, 1), ("dishwasher", 0.5, 1),
                ("table", 0.5, 1), ("chair", 0.6, 4), ("washer", 0.1, 1), ("water_dispenser", 0.15, 1),
                ("plant", 0.2, 1)),
    "dining room": (("table", 0.95, 1), ("chair", 0.95, 4), ("refrigerator", 0.1, 1), ("sofa", 0.15, 1),
                    ("television", 0.15, 1), ("dresser", 0.1, 1), ("piano", 0.05, 1), ("water_dispenser", 0.1, 1),
                    ("plant", 0.4, 2)),
    "bedroom": (("bed", 0.95, 1), ("wardrobe_cabinet", 0.85, 1), ("dresser", 0.45, 1), ("desk", 0.35, 1),
                ("dressing_table", 0.3, 1), ("television", 0.4, 1), ("tv_stand", 0.2, 1), ("sofa", 0.1, 1),
                ("bookshelf", 0.1, 1), ("piano", 0.03, 1), ("chair", 0.4, 1), ("ottoman", 0.2, 1),
                ("loudspeaker", 0.1, 1), ("plant", 0.2, 1)),
    "bathroom": (("bathtub", 0.5, 1), ("shower", 0.5, 1), ("toilet", 0.95, 1), ("sink", 0.85, 1),
                 ("wardrobe_cabinet", 0.2, 1), ("washer", 0.1, 1), ("towel_rack", 0.4, 1), ("plant", 0.15, 1)),
    "office": (("desk", 0.95, 1), ("bookshelf", 0.7, 2), ("sofa", 0.2, 1), ("dresser", 0.1, 1),
               ("television", 0.1, 1), ("chair", 0.9, 1), ("plant", 0.3, 1)),
    "garage": (("car", 0.9, 1), ("wardrobe_cabinet", 0.1, 1), ("washer", 0.15, 1), ("gym_equipment", 0.1, 1),
               ("shoes_cabinet", 0.1, 1), ("table", 0.1, 1), ("chair", 0.1, 1), ("plant", 0.05, 1)),
    "gym": (("gym_equipment", 0.95, 2), ("television", 0.2, 1), ("piano", 0.05, 1), ("sofa", 0.1, 1),
            ("table", 0.2, 1), ("loudspeaker", 0.2, 1), ("chair", 0.2, 1), ("plant", 0.2, 1)),
    "balcony": (("table", 0.3, 1), ("chair", 0.6, 2), ("washer", 0.05, 1), ("plant", 0.3, 2)),
}
#: the smaller things that stand on furniture or hang on the wall over it, one drawn uniformly
THINGS_ON_FURNITURE: tuple[str, ...] = ("television", "loudspeaker", "plant")
#: class -> (chance that a thing stands on its top, chance that one hangs on the wall over it), one
#: draw for both; the chances are ours, set so that no class dominates what things stand on
SUPPORT_CHANCES: dict[str, tuple[float, float]] = {
    "tv_stand": (0.5, 0.4), "dresser": (0.5, 0.4), "desk": (0.5, 0.3), "fireplace": (0.4, 0.5),
    "table": (0.3, 0.0), "shoes_cabinet": (0.6, 0.0), "sofa": (0.0, 0.15), "bed": (0.0, 0.3),
}
ON_WALL_GAP = (0.3, 0.5)  # metres from the furniture's top to the bottom of what hangs over it
HIGHEST_TOP = 2.4  # metres: what hangs on a wall ends this far up at most (the ceiling is at 2.7)
#: class -> its size on or over furniture, as a fraction of its floor size per axis (OBJECT_SIZES);
#: a hung television is its screen alone, hence thinner and shorter than one standing on its foot
SMALL_SIZES: dict[tuple[str, bool], tuple[float, float, float]] = {
    ("television", False): (0.6, 0.6, 0.45), ("television", True): (0.9, 0.3, 0.45),
    ("loudspeaker", False): (0.7, 0.7, 0.35), ("loudspeaker", True): (0.7, 0.7, 0.35),
    ("plant", False): (0.6, 0.6, 0.4), ("plant", True): (0.6, 0.6, 0.4),
}
#: floor RGB of each room type (wood, tiles, concrete, rubber, stone), drawn 10% lighter or darker
FLOOR_RGB: dict[str, tuple[float, float, float]] = {
    "living room": (0.55, 0.4, 0.27), "kitchen": (0.78, 0.76, 0.7), "dining room": (0.5, 0.35, 0.22),
    "bedroom": (0.6, 0.46, 0.32), "bathroom": (0.82, 0.84, 0.86), "office": (0.46, 0.38, 0.3),
    "garage": (0.45, 0.45, 0.44), "gym": (0.25, 0.27, 0.3), "balcony": (0.62, 0.56, 0.5),
}

_NAME = re.compile(r"house-([a-z]+)-(\d+)")
_ROTATIONS = (0, 90, 180, 270)


@dataclass(frozen=True)
class Room:
    room_id: str  # e.g. "bedroom|2"
    room_type: str  # one of ROOM_TYPES
    bounds: tuple[float, float, float, float]  # wall centre lines: x_min, z_min, x_max, z_max (metres)
    floor_rgb: tuple[float, float, float]
    wall_rgb: tuple[float, float, float]

    @property
    def grid_bounds(self) -> tuple[int, int, int, int]:
        """The bounds in grid cells; the room's own cells lie strictly inside them."""
        return tuple(round(v / GRID_SIZE) for v in self.bounds)  # type: ignore[return-value]

    def contains(self, x: float | np.ndarray, z: float | np.ndarray) -> bool | np.ndarray:
        """Whether a floor point lies strictly inside the room's walls (for coordinate arrays, per point)."""
        x0, z0, x1, z1 = self.bounds
        return (x0 < x) & (x < x1) & (z0 < z) & (z < z1)


@dataclass(frozen=True)
class Doorway:
    rooms: tuple[str, str]  # the room ids it joins
    center: tuple[float, float]  # x, z of the opening's centre, on the wall's centre line
    heading: int  # the rotation that walks through it from rooms[0] into rooms[1]
    cells: tuple[tuple[int, int], ...]  # the reachable grid cells inside the opening (DOOR_WIDTH wide)


@dataclass(frozen=True)
class HouseObject:
    object_id: str  # e.g. "sofa|1": class and number in the house
    object_type: str  # one of OBJECT_CLASSES
    colour: str  # one of COLOURS
    room: str  # the room id it stands in
    box_min: tuple[float, float, float]  # its box, world frame (y = 0: it stands on the floor)
    box_max: tuple[float, float, float]
    facing: int  # rotation its front faces (0: +z, 90: +x, 180: -z, 270: -x)
    support: str | None = None  # the object it stands on or hangs over; None: it stands on the floor
    mounted: bool = False  # hung on the wall over `support` rather than standing on it

    @property
    def center(self) -> tuple[float, float, float]:
        return tuple((lo + hi) / 2 for lo, hi in zip(self.box_min, self.box_max))  # type: ignore[return-value]

    @property
    def size(self) -> tuple[float, float, float]:
        """Full extents along x, y, z."""
        return tuple(hi - lo for lo, hi in zip(self.box_min, self.box_max))  # type: ignore[return-value]


@dataclass(frozen=True)
class HouseObjectState(ObjectState):
    """ObjectState with what EQA asks about: the object's colour name and its room."""

    colour: str
    room: str  # room id
    room_type: str


@dataclass(frozen=True, eq=False)
class HouseLayout(RoomLayout):
    """A house as a layout: its reachable floor (`floor`, `cells`) and outer walls (`bounds`) as a
    room's, its objects and then its door frames as receptacles, and its rooms, doorways and large
    objects."""

    split: str = "train"
    index: int = 0
    rooms: tuple[Room, ...] = ()
    doorways: tuple[Doorway, ...] = ()
    objects: tuple[HouseObject, ...] = ()

    def room(self, room_id: str) -> Room:
        room = self._rooms_by_id.get(room_id)
        if room is None:
            raise KeyError(f"no room {room_id!r} in {self.scene}")
        return room

    def object(self, object_id: str) -> HouseObject:
        obj = self._objects_by_id.get(object_id)
        if obj is None:
            raise KeyError(f"no object {object_id!r} in {self.scene}")
        return obj

    @functools.cached_property
    def _rooms_by_id(self) -> dict[str, Room]:
        return {room.room_id: room for room in self.rooms}

    @functools.cached_property
    def _objects_by_id(self) -> dict[str, HouseObject]:
        return {obj.object_id: obj for obj in self.objects}

    def room_at(self, x: float, z: float) -> Room | None:
        """The room whose walls enclose a floor point (None on a wall line, e.g. in a doorway)."""
        return next((room for room in self.rooms if room.contains(x, z)), None)

    @functools.cached_property
    def cell_index(self) -> dict[tuple[int, int], int]:
        """Reachable grid cell -> its row in `floor`."""
        return {cell: i for i, cell in enumerate(map(tuple, np.round(self.floor / GRID_SIZE).astype(int).tolist()))}


def house_name(split: str, index: int) -> str:
    return f"house-{split}-{index}"


def parse_house_name(name: str) -> tuple[str, int]:
    """(split, index) of a house name such as "house-train-12"; ValueError for anything else."""
    match = _NAME.fullmatch(name) if isinstance(name, str) else None
    if match is None:
        raise ValueError(f"unknown house {name!r}; houses are named house-<split>-<index>, e.g. house-train-0")
    return _checked(match.group(1), int(match.group(2)))


def is_house_name(name: str) -> bool:
    return isinstance(name, str) and name.startswith("house-")


def load_house(name: str) -> HouseLayout:
    """The house of a name such as "house-unseen-3"; cached, so cheap to call again."""
    split, index = parse_house_name(name)
    return generate_house(index, split)


def generate_house(index: int, split: str = "train") -> HouseLayout:
    """House `index` of `split` (one of HOUSE_SPLITS): the same house every time; cached."""
    split, index = _checked(split, index)
    return _generate(split, index)


def doorway_id(number: int) -> str:
    """The instance id of a doorway's frame, `number` counting `doorways` from 1."""
    return f"{DOORWAY}|{number}"


def door_frame_parts(doorway: Doorway) -> tuple[tuple[tuple[float, ...], tuple[float, ...]], ...]:
    """The frame's jambs and lintel as boxes (lo, hi), world frame: DOOR_FRAME_WIDTH wide, centred on
    the opening's edges (so clear of its reachable cells by FLOOR_CLEARANCE), DOOR_FRAME_PROUD out
    of the wall on either side."""
    x, z = doorway.center
    edge, half = DOOR_WIDTH / 2, DOOR_FRAME_WIDTH / 2
    across = WALL_THICKNESS / 2 + DOOR_FRAME_PROUD
    springing = DOOR_HEIGHT - half  # where the jambs end and the lintel starts
    # (start, end along the wall from the centre, bottom, top)
    spans = ((-edge - half, -edge + half, 0.0, springing), (edge - half, edge + half, 0.0, springing),
             (-edge - half, edge + half, springing, DOOR_HEIGHT + half))
    along_x = doorway.heading in (0, 180)  # walked through along z: a wall of constant z
    parts = []
    for start, end, bottom, top in spans:
        if along_x:
            lo, hi = (x + start, bottom, z - across), (x + end, top, z + across)
        else:
            lo, hi = (x - across, bottom, z + start), (x + across, top, z + end)
        parts.append((_rounded(lo), _rounded(hi)))
    return tuple(parts)


def _checked(split: str, index: int) -> tuple[str, int]:
    if split not in HOUSE_SPLITS:
        raise ValueError(f"unknown house split {split!r}; choose one of {', '.join(HOUSE_SPLITS)}")
    count = HOUSE_SPLITS[split]
    if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < count:
        raise ValueError(f"unknown house index {index!r} in split {split!r}: its houses are 0..{count - 1}")
    return split, int(index)


# ---------------------------------------------------------------------------
# generation


@functools.lru_cache(maxsize=128)
def _generate(split: str, index: int) -> HouseLayout:
    rng = np.random.default_rng([zlib.crc32(b"house"), zlib.crc32(split.encode()), index])
    types = _room_types(rng, int(rng.integers(MIN_ROOMS, MAX_ROOMS + 1)))
    areas = [ROOM_AREAS[t] * rng.uniform(0.85, 1.15) for t in types]
    cells = sum(areas) / GRID_SIZE**2
    while True:  # a shape that cannot be cut into rooms is drawn again, a little larger
        aspect = rng.uniform(*HOUSE_ASPECT)
        width, depth = round(math.sqrt(cells * aspect)), round(math.sqrt(cells / aspect))
        rects = _treemap((0, 0, width, depth), list(zip(types, areas)))
        if rects is not None:
            break
        cells *= 1.03
    numbers: dict[str, int] = {}
    rooms = []
    for room_type, rect in rects:
        numbers[room_type] = numbers.get(room_type, 0) + 1
        wall = colorsys.hsv_to_rgb(rng.uniform(0, 1), rng.uniform(0.03, 0.18), rng.uniform(0.8, 0.93))
        floor = tuple(min(1.0, c * rng.uniform(0.9, 1.1)) for c in FLOOR_RGB[room_type])
        rooms.append(Room(f"{room_type}|{numbers[room_type]}", room_type, _rounded(v * GRID_SIZE for v in rect),
                          _rounded(floor), _rounded(wall)))
    doorways = _doorways(rng, rooms)
    furnisher = _Furnisher(rooms, doorways)
    for room in rooms:
        furnisher.furnish(rng, room)
    # Its own stream, so that what stands on the furniture leaves the floor as it was drawn.
    furnisher.dress(np.random.default_rng([zlib.crc32(b"house things"), zlib.crc32(split.encode()), index]))
    floor = np.array(sorted(furnisher.reachable), dtype=np.float64) * GRID_SIZE
    receptacles = _receptacles(floor, rooms, doorways, furnisher.objects)
    return HouseLayout(house_name(split, index), floor, receptacles,
                       (0.0, 0.0, width * GRID_SIZE, depth * GRID_SIZE),
                       tuple(sorted({o.object_type for o in furnisher.objects})), split, index, tuple(rooms),
                       tuple(doorways), tuple(furnisher.objects))


def _receptacles(floor: np.ndarray, rooms: list[Room], doorways: list[Doorway],
                 objects: list[HouseObject]) -> tuple[ReceptacleSpec, ...]:
    """Every object, then every doorway's frame, as a non-openable receptacle holding nothing."""
    rooms_by_id = {room.room_id: room for room in rooms}
    specs = [ReceptacleSpec(obj.object_id, obj.object_type, obj.object_type, obj.center, obj.size, False,
                            _looking_pose(floor, rooms_by_id[obj.room], obj), 0, obj.facing)
             for obj in objects]
    for number, doorway in enumerate(doorways, start=1):
        parts = np.array(door_frame_parts(doorway))  # (part, lo | hi, axis)
        lo, hi = parts[:, 0].min(axis=0), parts[:, 1].max(axis=0)
        x, z = doorway.cells[len(doorway.cells) // 2]
        pose = AgentPose(x * GRID_SIZE, z * GRID_SIZE, doorway.heading, 0)
        specs.append(ReceptacleSpec(doorway_id(number), DOORWAY, DOORWAY, _rounded((lo + hi) / 2),
                                    _rounded(hi - lo), False, pose, 0, doorway.heading))
    return tuple(specs)


def _looking_pose(floor: np.ndarray, room: Room, obj: HouseObject) -> AgentPose:
    """The pose that sees the object with the least tilt, then nearest the middle of its front
    (then first in `floor`, rotation and horizon order)."""
    cells, rotations, horizons = np.nonzero(_seeing(floor, room, obj))
    dx, dz = DIRECTIONS[obj.facing]
    front = np.array([obj.center[0] + dx * obj.size[0] / 2, obj.center[2] + dz * obj.size[2] / 2])
    distance = np.round(np.hypot(*(floor[cells] - front).T), 6)  # equal for cells mirrored about the front
    tilt = np.abs(np.array(HORIZONS)[horizons])
    best = np.lexsort((distance, tilt))[0]  # a stable sort: ties stay in np.nonzero's order
    return AgentPose(float(floor[cells[best], 0]), float(floor[cells[best], 1]), _ROTATIONS[rotations[best]],
                     HORIZONS[horizons[best]])


def _room_types(rng: np.random.Generator, count: int) -> list[str]:
    types = [room_type for room_type, least in REQUIRED_ROOMS if count >= least]
    while len(types) < count:
        options = [t for t in ROOM_WEIGHTS if t in REPEATABLE_ROOMS or t not in types]
        weights = np.array([ROOM_WEIGHTS[t] for t in options])
        types.append(options[int(rng.choice(len(options), p=weights / weights.sum()))])
    return types


def _treemap(rect: tuple[int, int, int, int], rooms: list[tuple[str, float]]) -> list | None:
    """Cut `rect` (grid cells) into one rectangle per (type, area), areas in proportion; None
    where a cut would leave a side under MIN_ROOM_SIDE."""
    x0, z0, x1, z1 = rect
    if len(rooms) == 1:
        return [(rooms[0][0], rect)]
    ordered = sorted(rooms, key=lambda room: -room[1])
    first, second, first_area, second_area = [], [], 0.0, 0.0
    for room in ordered:  # greedy halves of about equal area
        if first_area <= second_area:
            first.append(room)
            first_area += room[1]
        else:
            second.append(room)
            second_area += room[1]
    share = first_area / (first_area + second_area)
    along_x = (x1 - x0) >= (z1 - z0)
    low, high = (x0, x1) if along_x else (z0, z1)
    cut = low + round(share * (high - low))
    cut = min(max(cut, low + MIN_ROOM_SIDE), high - MIN_ROOM_SIDE)
    if cut < low + MIN_ROOM_SIDE or min(x1 - x0, z1 - z0) < MIN_ROOM_SIDE:
        return None
    parts = ((x0, z0, cut, z1), (cut, z0, x1, z1)) if along_x else ((x0, z0, x1, cut), (x0, cut, x1, z1))
    a, b = _treemap(parts[0], first), _treemap(parts[1], second)
    return None if a is None or b is None else a + b


def _shared_wall(a: Room, b: Room) -> tuple[str, int, int, int] | None:
    """Where rooms a and b touch: (axis of the wall line, its grid coordinate, overlap start, end)."""
    ax0, az0, ax1, az1 = a.grid_bounds
    bx0, bz0, bx1, bz1 = b.grid_bounds
    for line, touching, low, high in (("x", ax1 == bx0 or bx1 == ax0, max(az0, bz0), min(az1, bz1)),
                                      ("z", az1 == bz0 or bz1 == az0, max(ax0, bx0), min(ax1, bx1))):
        if touching and high - low >= 2 * DOOR_MARGIN:
            coordinate = (ax1 if ax1 == bx0 else ax0) if line == "x" else (az1 if az1 == bz0 else az0)
            return line, coordinate, low, high
    return None


def _doorways(rng: np.random.Generator, rooms: list[Room]) -> list[Doorway]:
    """A seeded spanning tree of the rooms that share enough wall, and a few doorways more."""
    pairs = [(i, j, wall) for i in range(len(rooms)) for j in range(i + 1, len(rooms))
             if (wall := _shared_wall(rooms[i], rooms[j])) is not None]
    order = rng.permutation(len(pairs))
    group = list(range(len(rooms)))

    def root(i: int) -> int:
        while group[i] != i:
            i = group[i]
        return i

    doorways = []
    for k in order:
        i, j, wall = pairs[k]
        joins = root(i) != root(j)
        dead_end = any(rooms[r].room_type in DEAD_END_ROOMS for r in (i, j))
        if joins or (not dead_end and rng.random() < EXTRA_DOOR_PROBABILITY):
            group[root(i)] = root(j)
            doorways.append(_doorway(rng, rooms[i], rooms[j], wall))
    return doorways


def _doorway(rng: np.random.Generator, a: Room, b: Room, wall: tuple[str, int, int, int]) -> Doorway:
    line, coordinate, low, high = wall
    centre = int(rng.integers(low + DOOR_MARGIN, high - DOOR_MARGIN + 1))
    if line == "x":  # a wall of constant x: walk along x through it
        cells = tuple((coordinate, centre + k) for k in (-1, 0, 1))
        heading = 90 if a.grid_bounds[2] == coordinate else 270
        position = (coordinate * GRID_SIZE, centre * GRID_SIZE)
    else:
        cells = tuple((centre + k, coordinate) for k in (-1, 0, 1))
        heading = 0 if a.grid_bounds[3] == coordinate else 180
        position = (centre * GRID_SIZE, coordinate * GRID_SIZE)
    return Doorway((a.room_id, b.room_id), position, heading, cells)


class _Furnisher:
    """Places objects room by room, keeping every room walkable and every object in sight."""

    def __init__(self, rooms: list[Room], doorways: list[Doorway]):
        self.objects: list[HouseObject] = []
        self.reachable: set[tuple[int, int]] = {cell for d in doorways for cell in d.cells}
        self._room_cells: dict[str, set[tuple[int, int]]] = {}
        self._doors: dict[str, list[Doorway]] = {room.room_id: [] for room in rooms}
        for d in doorways:
            for room_id in d.rooms:
                self._doors[room_id].append(d)
        for room in rooms:
            x0, z0, x1, z1 = room.grid_bounds
            cells = {(x, z) for x in range(x0 + 1, x1) for z in range(z0 + 1, z1)}
            self._room_cells[room.room_id] = cells
            self.reachable |= cells
        self._counts: dict[str, int] = {}

    def furnish(self, rng: np.random.Generator, room: Room) -> None:
        for object_type, probability, most in ROOM_FURNITURE[room.room_type]:
            if rng.random() >= probability:
                continue
            for _ in range(1 + int(rng.integers(most))):
                size = tuple(float(v) for v in np.array(OBJECT_SIZES[object_type]) * rng.uniform(1 - SIZE_JITTER, 1 + SIZE_JITTER, 3))
                colour = str(rng.choice(CLASS_COLOURS[object_type]))
                self._place(rng, room, object_type, size, colour)

    def _place(self, rng: np.random.Generator, room: Room, object_type: str, size: tuple[float, float, float],
               colour: str) -> None:
        candidates = self._candidates(room, object_type, size)
        placed = [o for o in self.objects if o.room == room.room_id]
        for k in rng.permutation(len(candidates))[:PLACEMENT_TRIES]:
            footprint, facing = candidates[k]
            gap = 0.0 if object_type == "chair" else OBJECT_GAP  # chairs draw up to tables and walls
            if any(_overlap(footprint, _footprint(o), gap) for o in placed):
                continue
            if any(_overlap(footprint, zone, 0.0) for zone in self._approaches(room)):
                continue
            kept = {c for c in self._room_cells[room.room_id] if c in self.reachable} - _blocked(footprint)
            doors = {c for d in self._doors[room.room_id] for c in d.cells}
            if not _connected(kept | doors):
                continue
            x0, z0, x1, z1, height = _rounded(footprint + (size[2],))
            number = self._counts.get(object_type, 0) + 1
            obj = HouseObject(f"{object_type}|{number}", object_type, colour, room.room_id, (x0, 0.0, z0),
                              (x1, height, z1), facing)
            if not all(_seen_from(kept, o) for o in placed + [obj]):
                continue
            self._counts[object_type] = number
            self.objects.append(obj)
            self.reachable -= _blocked(footprint)
            return

    def dress(self, rng: np.random.Generator) -> None:
        """Put a thing on or over some of the furniture placed so far (see the module's docstring)."""
        for support in list(self.objects):
            on_top, on_wall = SUPPORT_CHANCES.get(support.object_type, (0.0, 0.0))
            draw = rng.random()
            if draw < on_top + on_wall:
                self._place_on(rng, support, str(rng.choice(THINGS_ON_FURNITURE)), mounted=draw >= on_top)

    def _place_on(self, rng: np.random.Generator, support: HouseObject, object_type: str, mounted: bool) -> None:
        jitter = rng.uniform(1 - SIZE_JITTER, 1 + SIZE_JITTER, 3)
        width, depth, height = np.array(OBJECT_SIZES[object_type]) * SMALL_SIZES[object_type, mounted] * jitter
        colour = str(rng.choice(CLASS_COLOURS[object_type]))
        # the support's extents across and along its facing
        across, along = (support.size[2], support.size[0]) if support.facing in (90, 270) else support.size[::2]
        width, depth = min(width, across), min(depth, along)
        shift = rng.uniform(-(across - width) / 2, (across - width) / 2)
        back = -(along - depth) / 2 if mounted else 0.0  # a hung thing's back is the wall
        bottom = support.box_max[1] + (float(rng.uniform(*ON_WALL_GAP)) if mounted else 0.0)
        if bottom + height > HIGHEST_TOP:
            return
        dx, dz = DIRECTIONS[support.facing]
        x = support.center[0] + dz * shift + dx * back
        z = support.center[2] + dx * shift + dz * back
        x0, z0, x1, z1 = _rounded(_oriented(x, z, width, depth, support.facing))
        number = self._counts.get(object_type, 0) + 1
        obj = HouseObject(f"{object_type}|{number}", object_type, colour, support.room, (x0, round(bottom, 4), z0),
                          (x1, round(bottom + float(height), 4), z1), support.facing, support.object_id, mounted)
        if not _seen_from({c for c in self._room_cells[support.room] if c in self.reachable}, obj):
            return
        self._counts[object_type] = number
        self.objects.append(obj)

    def _approaches(self, room: Room) -> list[tuple[float, float, float, float]]:
        """The floor before each of the room's doorways that objects keep clear of."""
        zones = []
        half = DOOR_WIDTH / 2 + GRID_SIZE
        for d in self._doors[room.room_id]:
            x, z = d.center
            if d.heading in (90, 270):
                zones.append((x - DOOR_APPROACH, z - half, x + DOOR_APPROACH, z + half))
            else:
                zones.append((x - half, z - DOOR_APPROACH, x + half, z + DOOR_APPROACH))
        return zones

    def _candidates(self, room: Room, object_type: str, size: tuple[float, float, float]) -> list:
        """(footprint, facing) of every place to try: against each wall, anywhere, or at a table's side."""
        width, depth, _ = size
        inner = np.array(room.bounds) + np.array([1, 1, -1, -1]) * (WALL_THICKNESS / 2 + WALL_GAP)
        step = GRID_SIZE / 2
        found = []
        if object_type == "chair":
            for table in (o for o in self.objects if o.room == room.room_id and o.object_type == "table"):
                found += _around(table, width, depth)
        if object_type in FREE_STANDING or (object_type == "chair" and found):
            if object_type != "chair":
                for x in np.arange(inner[0] + 0.5, inner[2] - 0.5 + 1e-9, step):
                    for z in np.arange(inner[1] + 0.5, inner[3] - 0.5 + 1e-9, step):
                        for facing in (0, 90):
                            found.append((_oriented(x, z, width, depth, facing), facing))
            return [(f, r) for f, r in found if _inside(f, inner)]
        for facing in _ROTATIONS:  # back against the wall behind, front into the room
            dx, dz = DIRECTIONS[facing]
            if dx:
                back = inner[0] if dx > 0 else inner[2]
                x = back + dx * depth / 2
                lateral = np.arange(inner[1] + width / 2, inner[3] - width / 2 + 1e-9, step)
                found += [(_oriented(x, z, width, depth, facing), facing) for z in lateral]
            else:
                back = inner[1] if dz > 0 else inner[3]
                z = back + dz * depth / 2
                lateral = np.arange(inner[0] + width / 2, inner[2] - width / 2 + 1e-9, step)
                found += [(_oriented(x, z, width, depth, facing), facing) for x in lateral]
        return [(f, r) for f, r in found if _inside(f, inner)]


def _rounded(values) -> tuple[float, ...]:
    return tuple(round(float(v), 4) for v in values)


def _oriented(x: float, z: float, width: float, depth: float, facing: int) -> tuple[float, float, float, float]:
    """The floor footprint (x_lo, z_lo, x_hi, z_hi) of an object centred at (x, z) facing `facing`."""
    half_x, half_z = (depth / 2, width / 2) if facing in (90, 270) else (width / 2, depth / 2)
    return (x - half_x, z - half_z, x + half_x, z + half_z)


def _around(table: HouseObject, width: float, depth: float) -> list:
    """Chair footprints at the middle of each side of a table, each facing the table."""
    x0, _, z0 = table.box_min
    x1, _, z1 = table.box_max
    cx, cz = (x0 + x1) / 2, (z0 + z1) / 2
    reach = depth / 2 + 0.02
    return [(_oriented(cx, z0 - reach, width, depth, 0), 0), (_oriented(cx, z1 + reach, width, depth, 180), 180),
            (_oriented(x0 - reach, cz, width, depth, 90), 90), (_oriented(x1 + reach, cz, width, depth, 270), 270)]


def _inside(footprint, inner) -> bool:
    return inner[0] <= footprint[0] and inner[1] <= footprint[1] and footprint[2] <= inner[2] and footprint[3] <= inner[3]


def _footprint(obj: HouseObject) -> tuple[float, float, float, float]:
    return (obj.box_min[0], obj.box_min[2], obj.box_max[0], obj.box_max[2])


def _overlap(a, b, gap: float) -> bool:
    return a[0] < b[2] + gap and b[0] < a[2] + gap and a[1] < b[3] + gap and b[1] < a[3] + gap


def _blocked(footprint) -> set[tuple[int, int]]:
    """The grid cells within FLOOR_CLEARANCE of a footprint."""
    x0, z0, x1, z1 = footprint
    cells = set()
    for x in range(math.floor((x0 - FLOOR_CLEARANCE) / GRID_SIZE), math.ceil((x1 + FLOOR_CLEARANCE) / GRID_SIZE) + 1):
        for z in range(math.floor((z0 - FLOOR_CLEARANCE) / GRID_SIZE), math.ceil((z1 + FLOOR_CLEARANCE) / GRID_SIZE) + 1):
            px, pz = x * GRID_SIZE, z * GRID_SIZE
            if math.hypot(max(x0 - px, 0.0, px - x1), max(z0 - pz, 0.0, pz - z1)) < FLOOR_CLEARANCE:
                cells.add((x, z))
    return cells


def _connected(cells: set[tuple[int, int]]) -> bool:
    """Whether the cells form one 4-connected piece."""
    return len(connected_components(cells)) == 1


def _seen_from(cells: set[tuple[int, int]], obj: HouseObject) -> bool:
    points = np.array(list(cells), dtype=np.float64).reshape(-1, 2) * GRID_SIZE
    # Only points within VIEW_DISTANCE can see it: test the 16 headings and horizons on those alone.
    return bool(_sees(points[_near(points, obj)], obj).any())


def _near(points: np.ndarray, obj: HouseObject) -> np.ndarray:
    """(N,): whether each floor point (N, 2) is within VIEW_DISTANCE of the object's footprint."""
    lo, hi = np.array(obj.box_min)[[0, 2]], np.array(obj.box_max)[[0, 2]]
    return np.hypot(*np.maximum(np.maximum(lo - points, 0.0), points - hi).T) <= VIEW_DISTANCE


# ---------------------------------------------------------------------------
# viewing, distances and start poses


def _view_axes() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The camera's forward, up and right unit vectors (3, rotations * horizons), THOR axes: x right
    of heading 0, y up, z ahead."""
    forward, up, right = [], [], []
    for rotation in _ROTATIONS:
        heading = math.radians(rotation)
        for horizon in HORIZONS:
            pitch = math.radians(horizon)
            forward.append([math.sin(heading) * math.cos(pitch), -math.sin(pitch), math.cos(heading) * math.cos(pitch)])
            up.append([math.sin(heading) * math.sin(pitch), math.cos(pitch), math.cos(heading) * math.sin(pitch)])
            right.append([math.cos(heading), 0.0, -math.sin(heading)])
    return np.array(forward).T, np.array(up).T, np.array(right).T


_FORWARD, _UP, _RIGHT = _view_axes()


def _seeing(floor: np.ndarray, room: Room, obj: HouseObject) -> np.ndarray:
    """(cells, rotations, horizons): whether each pose on the reachable floor (cells, 2) sees the
    object; only those in its room can, its walls hiding it from the rest."""
    in_room = room.contains(floor[:, 0], floor[:, 1])
    seen = np.zeros((len(floor), len(_ROTATIONS), len(HORIZONS)), dtype=bool)
    seen[in_room] = _sees(floor[in_room], obj)
    return seen


def _sees(points: np.ndarray, obj: HouseObject) -> np.ndarray:
    """(N, rotations, horizons): whether an agent at each floor point (N, 2), turned and tilted
    so, sees the object: within VIEW_DISTANCE of its footprint, its centre in view."""
    near = _near(points, obj)
    rel = np.column_stack([obj.center[0] - points[:, 0], np.full(len(points), obj.center[1] - CAMERA_HEIGHT),
                           obj.center[2] - points[:, 1]])
    limit = math.tan(math.radians(FIELD_OF_VIEW / 2)) * VIEW_MARGIN
    along = rel @ _FORWARD
    seen = (near[:, None] & (along > 0.1) & (np.abs(rel @ _RIGHT) <= limit * along)
            & (np.abs(rel @ _UP) <= limit * along))
    return seen.reshape(len(points), len(_ROTATIONS), len(HORIZONS))


@functools.lru_cache(maxsize=256)
def _distance_table(layout: HouseLayout, object_id: str) -> np.ndarray:
    """(cells, rotations, horizons) actions from each reachable pose to one that sees the object
    (-1: none does), by breadth-first search backwards from the poses that see it."""
    obj = layout.object(object_id)
    index = layout.cell_index
    distance = np.full((len(layout.floor), len(_ROTATIONS), len(HORIZONS)), -1, dtype=np.int32)
    sees = _seeing(layout.floor, layout.room(obj.room), obj)
    frontier = deque(zip(*np.nonzero(sees)))
    distance[sees] = 0
    cells = list(index)
    while frontier:
        c, r, h = frontier.popleft()
        d = distance[c, r, h] + 1
        x, z = cells[c]
        dx, dz = DIRECTIONS[_ROTATIONS[r]]
        previous = [(c, (r + 1) % 4, h), (c, (r - 1) % 4, h)]  # turned here by RotateLeft / RotateRight
        if h > 0:
            previous.append((c, r, h - 1))
        if h < len(HORIZONS) - 1:
            previous.append((c, r, h + 1))
        behind = index.get((x - dx, z - dz))
        if behind is not None:  # MoveAhead from the cell behind
            previous.append((behind, r, h))
        for state in previous:
            if distance[state] < 0:
                distance[state] = d
                frontier.append(state)
    return distance


def _state(layout: HouseLayout, pose: AgentPose) -> tuple[int, int, int]:
    cell = layout.cell_index.get(pose.cell)
    if cell is None or pose.rotation % 360 not in _ROTATIONS or pose.horizon not in HORIZONS:
        raise ValueError(f"pose {pose} is not a reachable pose in {layout.scene}")
    return cell, _ROTATIONS.index(pose.rotation % 360), HORIZONS.index(pose.horizon)


def path_length(layout: HouseLayout, pose: AgentPose, object_id: str) -> int:
    """The fewest AI2-THOR actions from `pose` to a pose that sees the object (0 if it already does)."""
    return int(_distance_table(layout, object_id)[_state(layout, pose)])


def viewing_poses(layout: HouseLayout, object_id: str) -> tuple[AgentPose, ...]:
    """Every reachable pose that sees the object (the poses at distance 0 in its distance table,
    found without the search that fills the rest of the table)."""
    obj = layout.object(object_id)
    return _poses_at(layout, _seeing(layout.floor, layout.room(obj.room), obj))


def start_pose_near(layout: HouseLayout, object_id: str, seed: int, actions: int = EQA_START_ACTIONS) -> AgentPose:
    """A seeded pose at horizon 0 exactly `actions` actions from seeing the object."""
    table = _distance_table(layout, object_id)
    at = np.zeros(table.shape, dtype=bool)
    at[:, :, HORIZONS.index(0)] = table[:, :, HORIZONS.index(0)] == actions
    poses = _poses_at(layout, at)
    if not poses:
        raise ValueError(f"no pose in {layout.scene} is {actions} actions from {object_id!r}")
    rng = np.random.default_rng([zlib.crc32(layout.scene.encode()), zlib.crc32(object_id.encode()), int(seed)])
    return poses[int(rng.integers(len(poses)))]


def _poses_at(layout: HouseLayout, mask: np.ndarray) -> tuple[AgentPose, ...]:
    return tuple(AgentPose(float(layout.floor[c, 0]), float(layout.floor[c, 1]), _ROTATIONS[r], HORIZONS[h])
                 for c, r, h in zip(*np.nonzero(mask)))

