"""The knowledge state shared by all controllers: each reads all of it, writes only its own section."""

from hiprl.knowledge.grid import FREE, OCCUPIED, UNKNOWN, GridFrame
from hiprl.knowledge.object_map import OBJECT_MAP_CLASSES, object_map
from hiprl.knowledge.records import (
    Box3D,
    Goal,
    KnownObject,
    KnownReceptacle,
    ObjectRecord,
    ReceptacleRecord,
    ReceptacleStatus,
)
from hiprl.knowledge.rooms import RoomRegions
from hiprl.knowledge.state import (
    DetectionsWriter,
    GoalWriter,
    InteractionWriter,
    KnowledgeState,
    KnowledgeView,
    Section,
    SectionClaimed,
    SpaceView,
    SpaceWriter,
)

__all__ = [
    "FREE",
    "OBJECT_MAP_CLASSES",
    "OCCUPIED",
    "UNKNOWN",
    "Box3D",
    "DetectionsWriter",
    "Goal",
    "GoalWriter",
    "GridFrame",
    "InteractionWriter",
    "KnowledgeState",
    "KnowledgeView",
    "KnownObject",
    "KnownReceptacle",
    "ObjectRecord",
    "ReceptacleRecord",
    "ReceptacleStatus",
    "RoomRegions",
    "Section",
    "SectionClaimed",
    "SpaceView",
    "SpaceWriter",
    "object_map",
]
