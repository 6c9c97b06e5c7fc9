"""The splits IQA and VSP episodes are drawn from, and the seeded search that
makes every episode a pure function of (split, master seed, index).

An episode's room is fully determined by (scene, seed) through the
simulator's pure-data spawner, so a generator draws what it wants (room,
object, target answer) from the episode's own random stream and then tries
spawn seeds from the split's seed pool until the spawned room fits. Episode i
never depends on episodes before it: any prefix of a split is stable and
cheap. Train and seen-room test episodes share the training rooms but take
their seeds from disjoint pools.
"""

from __future__ import annotations

import random
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache, lru_cache
from typing import TypeVar

from hiprl.sim.layout import TEST_SCENES, TRAIN_SCENES, load_layout
from hiprl.sim.spawn import spawn_objects
from hiprl.tasks.contents import RoomContents

T = TypeVar("T")

#: Distinct spawn seeds a split uses per room. Episodes of one room share them
#: (with different questions): the training split's 102,000 IQA and VSP episodes
#: need at most 25,600 spawns (about 0.3 ms each) instead of one per candidate.
SEED_POOL_SIZE = 1024
#: Spawn seeds tried for one draw before the draw is abandoned and redrawn.
SEED_TRIES = 64
#: Draws tried for one episode before generation gives up (a bug or a broken spawner).
DRAW_TRIES = 100


@dataclass(frozen=True)
class Split:
    name: str
    code: int  # mixed into every episode's random stream
    rooms: tuple[str, ...]
    seed_base: int  # the split's spawn seeds are seed_base + [0, SEED_POOL_SIZE)


SPLITS: dict[str, Split] = {
    "train": Split("train", 0, tuple(TRAIN_SCENES), 0),
    "seen": Split("seen", 1, tuple(TRAIN_SCENES), 1_000_000),
    "unseen": Split("unseen", 2, tuple(TEST_SCENES), 2_000_000),
}


def get_split(name: str) -> Split:
    try:
        return SPLITS[name]
    except KeyError:
        raise ValueError(f"unknown split {name!r}; expected one of {', '.join(SPLITS)}") from None


def check_count(count: int | None, size: int, what: str) -> int:
    """The number of episodes to make: `count`, or the whole split when None."""
    if count is None:
        return size
    if not 0 <= count <= size:
        raise ValueError(f"{what} has {size} episodes; asked for {count}")
    return count


def check_seed(seed: int) -> None:
    if not isinstance(seed, int) or seed < 0:
        raise ValueError(f"the generation seed must be a non-negative integer, got {seed!r}")


@cache
def receptacle_classes(scene: str) -> frozenset[str]:
    """IQUAD classes of the room's receptacles (independent of the spawn seed)."""
    return frozenset(spec.iquad_type for spec in load_layout(scene).receptacles)


@cache
def room_contents(scene: str, seed: int) -> RoomContents:
    """What the spawner puts where in this room for this seed."""
    layout = load_layout(scene)
    iquad_type = {spec.object_id: spec.iquad_type for spec in layout.receptacles}
    spawned = spawn_objects(layout, seed)
    used = Counter(obj.parent for obj in spawned)
    with_room = (spec.iquad_type for spec in layout.receptacles if used[spec.object_id] < spec.capacity)
    return RoomContents.from_placements(
        ((obj.object_type, iquad_type[obj.parent]) for obj in spawned), receptacle_classes(scene), with_room
    )


class EpisodeRandom:
    """A random stream keyed by integers. It draws only through random.Random.random(),
    whose sequence for a given seed Python keeps the same across versions."""

    def __init__(self, *key: int):
        self._random = random.Random(":".join(map(str, key)))

    def below(self, n: int) -> int:
        return min(int(self._random.random() * n), n - 1)

    def choice(self, options: Sequence[T]) -> T:
        return options[self.below(len(options))]

    def order(self, n: int) -> tuple[int, ...]:
        return tuple(sorted(range(n), key=lambda _: self._random.random()))


def balanced_choice(values: Sequence[T], *key: int) -> T:
    """values[k] for the episode numbered key[-1], each value exactly once in every
    consecutive block of len(values) episodes, in a seeded order per block."""
    *stream, index = key
    return values[_block_order(len(values), *stream, index // len(values))[index % len(values)]]


@lru_cache(maxsize=64)
def _block_order(size: int, *key: int) -> tuple[int, ...]:
    return EpisodeRandom(*key).order(size)


def find_seed(
    rng: EpisodeRandom, split: Split, scene: str, fits: Callable[[RoomContents], bool]
) -> int | None:
    """A spawn seed from the split's pool whose room fits, or None after SEED_TRIES."""
    for _ in range(SEED_TRIES):
        seed = split.seed_base + rng.below(SEED_POOL_SIZE)
        if fits(room_contents(scene, seed)):
            return seed
    return None
