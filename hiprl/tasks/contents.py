"""What a room holds, as the tasks need it: how many of each small class lie in
each IQUAD receptacle class, and which receptacle classes the room has.

Built either from the simulator's pure-data spawner (to generate episodes
without a simulator) or from a SceneMetadata (to judge answers and success at
the end of an episode), so that both agree by construction.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property

from hiprl.sim.types import ObjectState, SceneMetadata


@dataclass(frozen=True)
class RoomContents:
    """`placements[(object class, IQUAD class of its receptacle)]` counts small
    objects; a held object's receptacle is None. `classes_with_room` are the
    receptacle classes with at least one receptacle that has a free slot (known
    when built from the spawner; empty when built from metadata, which does not
    tell slots)."""

    placements: Counter[tuple[str, str | None]]
    receptacle_classes: frozenset[str]
    classes_with_room: frozenset[str] = frozenset()

    @classmethod
    def from_placements(
        cls, placements: Iterable[tuple[str, str | None]], receptacle_classes: Iterable[str],
        classes_with_room: Iterable[str] = (),
    ) -> RoomContents:
        return cls(Counter(placements), frozenset(receptacle_classes), frozenset(classes_with_room))

    @classmethod
    def from_metadata(cls, metadata: SceneMetadata) -> RoomContents:
        by_id = {obj.object_id: obj for obj in metadata.objects}

        def container_of(obj: ObjectState) -> str | None:
            if obj.parent is None or obj.object_id == metadata.held_object:
                return None
            return by_id[obj.parent].iquad_type

        placements = [(obj.iquad_type, container_of(obj)) for obj in metadata.objects if not obj.is_receptacle]
        if metadata.held_object is not None and metadata.held_object not in by_id:
            # A simulator may leave the held object out of the scene's objects; it is
            # still in the room. Its class is the id's first field, as in AI2-THOR ("Mug|1").
            placements.append((metadata.held_object.split("|")[0], None))
        return cls.from_placements(placements, (obj.iquad_type for obj in metadata.objects if obj.is_receptacle))

    @cached_property
    def _totals(self) -> Counter[str]:
        totals: Counter[str] = Counter()
        for (kind, _), n in self.placements.items():
            totals[kind] += n
        return totals

    def count(self, object_class: str, container_class: str | None = None) -> int:
        """Objects of the class in receptacles of the container class (None: anywhere)."""
        if container_class is None:
            return self._totals[object_class]
        return self.placements[(object_class, container_class)]
