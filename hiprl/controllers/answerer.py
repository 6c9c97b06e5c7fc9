"""The rule-based Answerer: IQA and EQA answers read off the knowledge state.

IQA. existence: some object of the class is known; counting: how many are known
(IQUAD's answers go up to 3); contains: some object of the class is known to
be in a receptacle of the container class. VSP has no answer.

EQA, about the question's subject: among the records of its class, one whose
surroundings say it stands in a room of the type the question names (where it names
one), then one the agent looked at, then the first seen:
- color, color_room: the colour namer's name for the colour feature of the subject's
  pixels (hiprl.perception.colour), from the view that showed the most of it;
- relate: the class of the known piece of furniture so related to the subject. "next to":
  of the furniture that does not stand or hang over other furniture (its box over another's
  footprint, starting no lower than RESTING_GAP under that one's top: a thing on furniture),
  the one whose box comes nearest the subject's on the floor plane; "on" / "above": of the
  furniture whose box overlaps the subject's on the floor plane and starts over its top, the
  one resting on it (its bottom within RESTING_GAP of the subject's top) / the lowest of
  those higher than that; "below" / "under": the same, with the subject over the furniture;
- location: the room type most probable given the classes of the furniture known in the
  subject's room, by the houses' furniture statistics (each room type's chance of holding
  each class on its floor or on its furniture, hiprl.sim.house_layout.ROOM_FURNITURE and
  SUPPORT_CHANCES), with every room type equally likely
  beforehand. The subject's room is its region of the map (hiprl.knowledge.rooms: observed free
  cells split at the known doorways): the furniture of that region, and the furniture within
  ROOM_RADIUS of the subject whose own region is unknown; a subject with no region of its
  own, the furniture within ROOM_RADIUS.
No subject known, or nothing to read: no answer (None), which is wrong.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np

from hiprl.knowledge import Goal, KnowledgeView, KnownReceptacle, RoomRegions
from hiprl.ontology import DOORWAY
from hiprl.perception.colour import ColourNamer
from hiprl.sim.house_layout import ROOM_FURNITURE, ROOM_TYPES, SUPPORT_CHANCES, THINGS_ON_FURNITURE

MAX_COUNT = 3  # IQUAD's counting answers are 0..3
ROOM_RADIUS = 3.0  # metres from the subject's box: about a room's half-width
UNLIKELY = 0.02  # the chance given a class a room type never holds (a stray record, a wide radius)
RESTING_GAP = 0.15  # metres between a top and a bottom that still rest on each other (boxes from depth are rough)

Answer = bool | int | str


def answer(view: KnowledgeView, goal: Goal) -> Answer | None:
    if goal.template == "eqa":
        return eqa_answer(view, goal)
    matching = [o for o in view.objects() if o.object_class == goal.object_class]
    if goal.template == "iqa_existence":
        return bool(matching)
    if goal.template == "iqa_counting":
        return min(len(matching), MAX_COUNT)
    if goal.template == "iqa_contains":
        classes = {r.record_id: r.receptacle_class for r in view.receptacles()}
        return any(classes.get(o.container) == goal.receptacle_class for o in matching)
    return None


def eqa_answer(view: KnowledgeView, goal: Goal) -> str | None:
    furniture = [k for k in view.receptacles() if k.receptacle_class != DOORWAY]
    candidates = [k for k in furniture if k.receptacle_class == goal.object_class]
    if not candidates:
        return None
    regions = room_regions(view)

    def preference(known: KnownReceptacle) -> tuple[bool, bool]:
        in_named_room = goal.room is None or room_of(known, furniture, regions) == goal.room
        return not in_named_room, not known.status.checked

    subject = min(candidates, key=preference)  # ties: the first seen
    others = [k for k in furniture if k.record_id != subject.record_id]
    if goal.asks in ("color", "color_room"):
        colour = subject.record.colour
        return None if colour is None else ColourNamer.load().name(colour)
    if goal.asks == "relate":
        related = _related(goal.relation, subject, others, furniture)
        return None if related is None else related.receptacle_class
    if goal.asks == "location":
        return room_of(subject, furniture, regions)
    raise ValueError(f"unknown EQA question type {goal.asks!r}")


def room_regions(view: KnowledgeView) -> RoomRegions:
    """The map's room regions, split at the doorways known so far."""
    return RoomRegions(view.space, [k for k in view.receptacles() if k.receptacle_class == DOORWAY])


def room_of(known: KnownReceptacle, furniture: list[KnownReceptacle], regions: RoomRegions) -> str:
    """The room type a piece of furniture most likely stands in, from the known furniture of its
    room (see the module's docstring for which furniture that is)."""
    region = regions.region_of(known)

    def roommate(other: KnownReceptacle) -> bool:
        if other.record_id == known.record_id:
            return False
        other_region = regions.region_of(other) if region else 0
        return other_region == region if other_region else _floor_gap(known, other) <= ROOM_RADIUS

    return most_likely_room(known.receptacle_class, [k.receptacle_class for k in furniture if roommate(k)])


def most_likely_room(subject_class: str, nearby_classes: list[str]) -> str:
    """The room type that best explains a subject's class and the classes around it."""
    chances = _room_chances()

    def log_likelihood(room_type: str) -> float:
        return sum(math.log(chances[room_type].get(c, UNLIKELY)) for c in [subject_class, *nearby_classes])

    return max(ROOM_TYPES, key=log_likelihood)  # ties: ROOM_TYPES' order


@cache
def _room_chances() -> dict[str, dict[str, float]]:
    """Each room type's chance of holding each class: on its floor (ROOM_FURNITURE), or standing on
    or hung over a piece of its furniture (SUPPORT_CHANCES, one of THINGS_ON_FURNITURE each)."""
    chances = {}
    for room_type in ROOM_TYPES:
        absent = {c: 1.0 - p for c, p, _ in ROOM_FURNITURE[room_type]}
        for support, present, _ in ROOM_FURNITURE[room_type]:
            dressed = present * sum(SUPPORT_CHANCES.get(support, (0.0, 0.0))) / len(THINGS_ON_FURNITURE)
            for thing in THINGS_ON_FURNITURE:
                absent[thing] = absent.get(thing, 1.0) * (1.0 - dressed)
        chances[room_type] = {c: max(1.0 - a, UNLIKELY) for c, a in absent.items()}
    return chances


def _related(relation: str | None, subject: KnownReceptacle, others: list[KnownReceptacle],
             furniture: list[KnownReceptacle]) -> KnownReceptacle | None:
    """The known furniture that best answers "what is <relation> the <subject>?" (see the module's
    docstring), None where none does."""
    lo, hi = subject.record.box.min, subject.record.box.max
    if relation == "next to":
        standing = [k for k in others if not _over_furniture(k, furniture)]
        return min(standing, key=lambda k: _floor_gap(subject, k), default=None)
    if relation in ("on", "above"):  # furniture over the subject: how far its bottom is over the subject's top
        heights = [(k.record.box.min[1] - hi[1], k) for k in others if _overlapping(subject, k)]
    elif relation in ("below", "under"):  # furniture under the subject: how far the subject's bottom is over its top
        heights = [(lo[1] - k.record.box.max[1], k) for k in others if _overlapping(subject, k)]
    else:
        raise ValueError(f"unknown EQA relation {relation!r}")
    if relation in ("on", "below"):
        resting = [(abs(height), k) for height, k in heights if abs(height) <= RESTING_GAP]
    else:
        resting = [(height, k) for height, k in heights if height > RESTING_GAP]
    return min(resting, key=lambda pair: pair[0], default=(None, None))[1]


def _over_furniture(known: KnownReceptacle, furniture: list[KnownReceptacle]) -> bool:
    """Whether a record stands or hangs over another's top: a thing on furniture. Its bottom is what
    tells, not its height from the floor: a record of furniture seen only from above starts high."""
    return any(other.record_id != known.record_id and _overlapping(known, other)
               and known.record.box.min[1] >= other.record.box.max[1] - RESTING_GAP for other in furniture)


def _overlapping(a: KnownReceptacle, b: KnownReceptacle) -> bool:
    """Whether two boxes' footprints overlap."""
    lo_a, hi_a, lo_b, hi_b = a.record.box.min, a.record.box.max, b.record.box.min, b.record.box.max
    return all(lo_a[k] < hi_b[k] and lo_b[k] < hi_a[k] for k in (0, 2))


def _floor_gap(a: KnownReceptacle, b: KnownReceptacle) -> float:
    """Distance between two boxes' footprints (0 where they touch or overlap)."""
    lo_a, hi_a = np.asarray(a.record.box.min), np.asarray(a.record.box.max)
    lo_b, hi_b = np.asarray(b.record.box.min), np.asarray(b.record.box.max)
    gap = np.maximum(np.maximum(lo_a - hi_b, lo_b - hi_a), 0.0)[[0, 2]]
    return float(np.hypot(*gap))
