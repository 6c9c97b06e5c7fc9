"""Visual Semantic Planning: "Put a mug in the sink." for the 13 small classes and
the six target receptacle classes of hiprl.ontology.VSP_TARGET_CLASSES (every
IQUAD receptacle class that can hold a small object: all but StoveBurner).

Every task is possible (the room has an object of the class and a receptacle
of the target class) and not done by the empty plan (no object of the class
starts in a receptacle of the target class).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from hiprl.ontology import CAN_CONTAIN, SINGULAR, SMALL_OBJECT_CLASSES, VSP_TARGET_CLASSES
from hiprl.sim.types import SceneMetadata
from hiprl.tasks import splits
from hiprl.tasks.contents import RoomContents
from hiprl.tasks.templates import indefinite_article

#: Tasks in each split, as in the paper.
SPLIT_SIZES: dict[str, int] = {"train": 25_200, "seen": 800, "unseen": 640}
#: Every (object class, target class) a task may ask for: the target can hold the object.
TASK_PAIRS: tuple[tuple[str, str], ...] = tuple(
    (object_class, target)
    for target in VSP_TARGET_CLASSES
    for object_class in SMALL_OBJECT_CLASSES
    if object_class in CAN_CONTAIN[target]
)
#: Target classes a kitchen has several of, spoken of with "a".
_SEVERAL = frozenset({"Cabinet", "TableTop"})
_TASK_CODE = 3  # tells VSP's random streams apart from IQA's three question types (0, 1, 2)


@dataclass(frozen=True)
class VSPEpisode:
    scene: str
    seed: int  # spawn seed: (scene, seed) fixes the room's objects
    task: str  # e.g. "Put a mug in the sink."
    object: str  # small object class
    target: str  # IQUAD receptacle class


def task_text(object_class: str, target: str) -> str:
    """The task as words: "Put an apple in the fridge.", "Put a fork on a table top."."""
    obj = SINGULAR[object_class]
    preposition = "on" if target == "TableTop" else "in"
    determiner = "a" if target in _SEVERAL else "the"
    return f"Put {indefinite_article(obj)} {obj} {preposition} {determiner} {SINGULAR[target]}."


def task_fits(object_class: str, target: str, contents: RoomContents) -> bool:
    """Possible in this room (an object of the class, and a target receptacle
    with a free slot to put it in), and not already done."""
    return (
        target in contents.classes_with_room
        and contents.count(object_class) > 0
        and contents.count(object_class, target) == 0
    )


def vsp_success(episode: VSPEpisode, metadata: SceneMetadata) -> bool:
    """An object of the class rests in a receptacle of the target class (not held),
    and every openable receptacle is closed: the paper's "everything closed at the end"."""
    if any(obj.is_receptacle and obj.openable and obj.is_open for obj in metadata.objects):
        return False
    return RoomContents.from_metadata(metadata).count(episode.object, episode.target) > 0


@cache
def _task_pairs(scene: str) -> tuple[tuple[str, str], ...]:
    return tuple(pair for pair in TASK_PAIRS if pair[1] in splits.receptacle_classes(scene))


def _episode(split: splits.Split, index: int, seed: int) -> VSPEpisode:
    rng = splits.EpisodeRandom(seed, split.code, _TASK_CODE, index)
    for _ in range(splits.DRAW_TRIES):
        scene = rng.choice(split.rooms)
        object_class, target = rng.choice(_task_pairs(scene))
        spawn_seed = splits.find_seed(rng, split, scene, lambda room: task_fits(object_class, target, room))
        if spawn_seed is not None:
            return VSPEpisode(scene, spawn_seed, task_text(object_class, target), object_class, target)
    raise RuntimeError(f"no room in split {split.name!r} gives a possible, unfinished VSP task")


def vsp_episodes(split: str, count: int | None = None, seed: int = 0) -> list[VSPEpisode]:
    """The first `count` tasks (default: all) of a split; deterministic in (split, seed),
    task i the same whatever `count` is."""
    chosen = splits.get_split(split)
    splits.check_seed(seed)
    total = splits.check_count(count, SPLIT_SIZES[split], f"VSP split {split!r}")
    return [_episode(chosen, i, seed) for i in range(total)]
