"""The knowledge state every controller shares.

It has four sections, each written by one owner:

- space (the Navigator): the free-space map, which cells have been in view,
  the poses visited;
- detections (the Object Detector): small objects and receptacles with class,
  3D box and, for small objects, the receptacle they are in or on;
- interaction (whoever acts on objects, the Planner): which receptacles were
  checked, opened, found full or unreachable; what is held; where objects
  were put;
- goal (the agent): the task.

Everyone reads everything through `KnowledgeState.view`, which hands out only
immutable records and read-only copies of the maps. Writing takes a writer,
and each section's writer can be claimed once: whoever claims it is the only
one able to change that section, and no API of a view or of another section's
writer reaches it.
"""

from __future__ import annotations

import dataclasses
import enum
import itertools

import numpy as np

from hiprl.knowledge.grid import CELL_STATES, UNKNOWN, GridFrame
from hiprl.knowledge.records import (
    Box3D,
    Goal,
    KnownObject,
    KnownReceptacle,
    ObjectRecord,
    ReceptacleRecord,
    ReceptacleStatus,
)
from hiprl.sim.types import AgentPose


class Section(enum.Enum):
    SPACE = "space"
    DETECTIONS = "detections"
    INTERACTION = "interaction"
    GOAL = "goal"


class SectionClaimed(PermissionError):
    """A section's writer was asked for a second time."""


class _Space:
    def __init__(self, frame: GridFrame):
        self.frame = frame
        self.cells = np.full(frame.shape, UNKNOWN, dtype=np.int8)
        self.seen = np.zeros(frame.shape, dtype=bool)
        self.visited: list[AgentPose] = []
        self.revision = 0  # bumps whenever a cell of the map changes


class _Detections:
    def __init__(self):
        self.objects: dict[str, ObjectRecord] = {}
        self.receptacles: dict[str, ReceptacleRecord] = {}
        self.ids = itertools.count()


class _Interaction:
    def __init__(self):
        self.status: dict[str, ReceptacleStatus] = {}
        self.held: str | None = None
        self.placed: dict[str, str] = {}  # object record id -> receptacle record id it was put in
        self.abandoned: set[str] = set()  # objects the agent tried and failed to pick up


def _read_only(array: np.ndarray) -> np.ndarray:
    copy = array.copy()
    copy.setflags(write=False)
    return copy


class SpaceView:
    """Read-only free-space map, coverage and visited poses."""

    def __init__(self, space: _Space):
        self.__space = space

    @property
    def frame(self) -> GridFrame:
        return self.__space.frame

    @property
    def cells(self) -> np.ndarray:
        """(nx, nz) int8: UNKNOWN, FREE or OCCUPIED (a read-only copy)."""
        return _read_only(self.__space.cells)

    @property
    def seen(self) -> np.ndarray:
        """(nx, nz) bool: cells that have been inside the camera's view at a detection (a read-only copy)."""
        return _read_only(self.__space.seen)

    @property
    def visited(self) -> tuple[AgentPose, ...]:
        return tuple(self.__space.visited)

    @property
    def revision(self) -> int:
        """Counts changes to the map's cells (not to coverage or visits)."""
        return self.__space.revision


class KnowledgeView:
    """Everything the knowledge state knows, read-only."""

    def __init__(self, space: _Space, detections: _Detections, interaction: _Interaction, goal: list):
        self.__detections = detections
        self.__interaction = interaction
        self.__goal = goal
        self.space = SpaceView(space)

    def _known_object(self, record: ObjectRecord) -> KnownObject:
        held = self.__interaction.held == record.record_id
        container = None if held else self.__interaction.placed.get(record.record_id, record.container)
        return KnownObject(record=record, container=container, held=held)

    def objects(self) -> tuple[KnownObject, ...]:
        return tuple(self._known_object(r) for r in self.__detections.objects.values())

    def object(self, record_id: str) -> KnownObject:
        try:
            return self._known_object(self.__detections.objects[record_id])
        except KeyError:
            raise KeyError(f"no object record {record_id!r}") from None

    def receptacles(self) -> tuple[KnownReceptacle, ...]:
        status = self.__interaction.status
        return tuple(KnownReceptacle(r, status.get(r.record_id, ReceptacleStatus()))
                     for r in self.__detections.receptacles.values())

    def receptacle(self, record_id: str) -> KnownReceptacle:
        try:
            record = self.__detections.receptacles[record_id]
        except KeyError:
            raise KeyError(f"no receptacle record {record_id!r}") from None
        return KnownReceptacle(record, self.__interaction.status.get(record_id, ReceptacleStatus()))

    @property
    def held(self) -> KnownObject | None:
        held = self.__interaction.held
        return None if held is None else self.object(held)

    @property
    def placed_objects(self) -> frozenset[str]:
        """Objects the agent itself put where they now are (their container is certain)."""
        return frozenset(self.__interaction.placed)

    @property
    def abandoned_objects(self) -> frozenset[str]:
        """Objects an interaction failed on; planning leaves them out."""
        return frozenset(self.__interaction.abandoned)

    @property
    def goal(self) -> Goal | None:
        return self.__goal[0]


class SpaceWriter:
    """The Navigator's section: the free-space map, coverage, visited poses."""

    def __init__(self, space: _Space):
        self.__space = space

    def set_cells(self, cells: np.ndarray) -> None:
        """Replace the whole map (navigation=gt is handed the true grid)."""
        cells = np.asarray(cells, dtype=np.int8)
        if cells.shape != self.__space.cells.shape:
            raise ValueError(f"map shape {cells.shape} does not match the frame {self.__space.cells.shape}")
        self.__space.cells[...] = cells
        self.__space.revision += 1

    def mark(self, a: np.ndarray, b: np.ndarray, state: int | str) -> None:
        """Set cells (array indices a, b) to a state; no-op when nothing changes."""
        value = CELL_STATES[state] if isinstance(state, str) else int(state)
        cells = self.__space.cells
        if np.any(cells[a, b] != value):
            cells[a, b] = value
            self.__space.revision += 1

    def mark_seen(self, mask: np.ndarray) -> None:
        if np.any(mask & ~self.__space.seen):
            self.__space.seen |= mask

    def record_visit(self, pose: AgentPose) -> None:
        self.__space.visited.append(pose)


class DetectionsWriter:
    """The Object Detector's section."""

    def __init__(self, detections: _Detections):
        self.__detections = detections

    def add_object(self, object_class: str, box: Box3D, score: float, instance_id: str | None,
                   container: str | None) -> str:
        record_id = f"obj{next(self.__detections.ids)}"
        self.__detections.objects[record_id] = ObjectRecord(record_id, object_class, box, score,
                                                            instance_id, container)
        return record_id

    def update_object(self, record_id: str, **changes) -> None:
        self.__detections.objects[record_id] = dataclasses.replace(self.__detections.objects[record_id], **changes)

    def add_receptacle(self, receptacle_class: str, box: Box3D, score: float, instance_id: str | None,
                       openable: bool, interaction_pose: AgentPose | None,
                       colour: tuple[float, ...] | None = None, colour_pixels: int = 0,
                       seen_from: AgentPose | None = None) -> str:
        record_id = f"rec{next(self.__detections.ids)}"
        self.__detections.receptacles[record_id] = ReceptacleRecord(
            record_id, receptacle_class, box, score, instance_id, openable, interaction_pose, colour, colour_pixels,
            seen_from)
        return record_id

    def update_receptacle(self, record_id: str, **changes) -> None:
        self.__detections.receptacles[record_id] = dataclasses.replace(
            self.__detections.receptacles[record_id], **changes)


class InteractionWriter:
    """The acting controller's section: receptacle status, the held object, placements."""

    def __init__(self, interaction: _Interaction, detections: _Detections):
        self.__interaction = interaction
        self.__detections = detections  # read only: to check that ids exist

    def set_status(self, receptacle_id: str, **changes: bool) -> None:
        if receptacle_id not in self.__detections.receptacles:
            raise KeyError(f"no receptacle record {receptacle_id!r}")
        old = self.__interaction.status.get(receptacle_id, ReceptacleStatus())
        self.__interaction.status[receptacle_id] = dataclasses.replace(old, **changes)

    def pick_up(self, object_id: str) -> None:
        if object_id not in self.__detections.objects:
            raise KeyError(f"no object record {object_id!r}")
        self.__interaction.held = object_id
        self.__interaction.placed.pop(object_id, None)

    def abandon_object(self, object_id: str) -> None:
        if object_id not in self.__detections.objects:
            raise KeyError(f"no object record {object_id!r}")
        self.__interaction.abandoned.add(object_id)

    def put(self, receptacle_id: str) -> None:
        """The held object is now in `receptacle_id`."""
        if self.__interaction.held is None:
            raise ValueError("put with nothing held")
        if receptacle_id not in self.__detections.receptacles:
            raise KeyError(f"no receptacle record {receptacle_id!r}")
        self.__interaction.placed[self.__interaction.held] = receptacle_id
        self.__interaction.held = None


class GoalWriter:
    def __init__(self, goal: list):
        self.__goal = goal

    def set(self, goal: Goal) -> None:
        self.__goal[0] = goal


class KnowledgeState:
    """The shared knowledge of one episode over a room's grid."""

    def __init__(self, frame: GridFrame):
        self.__space = _Space(frame)
        self.__detections = _Detections()
        self.__interaction = _Interaction()
        self.__goal: list[Goal | None] = [None]
        self.__claimed: set[Section] = set()
        self.view = KnowledgeView(self.__space, self.__detections, self.__interaction, self.__goal)

    def _claim(self, section: Section) -> None:
        if section in self.__claimed:
            raise SectionClaimed(f"the {section.value} section's writer is already held by another controller")
        self.__claimed.add(section)

    def claim_space(self) -> SpaceWriter:
        self._claim(Section.SPACE)
        return SpaceWriter(self.__space)

    def claim_detections(self) -> DetectionsWriter:
        self._claim(Section.DETECTIONS)
        return DetectionsWriter(self.__detections)

    def claim_interaction(self) -> InteractionWriter:
        self._claim(Section.INTERACTION)
        return InteractionWriter(self.__interaction, self.__detections)

    def claim_goal(self) -> GoalWriter:
        self._claim(Section.GOAL)
        return GoalWriter(self.__goal)
