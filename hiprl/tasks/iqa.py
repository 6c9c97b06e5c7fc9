"""Interactive Question Answering on IQUAD's three question types.

- `parse_question(text)`: any IQUAD question back to (type, object, container).
- `iqa_episodes(split, ...)`: the seeded, balanced question sets per split.
- `iqa_answer(question, metadata)`: the true answer in a scene.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from typing import Protocol

from hiprl.ontology import CAN_CONTAIN, IQUAD_RECEPTACLE_CLASSES, SMALL_OBJECT_CLASSES
from hiprl.sim.types import SceneMetadata
from hiprl.tasks import splits
from hiprl.tasks.contents import RoomContents
from hiprl.tasks.templates import CONTAINER, QUESTION_TYPES, load_templates, render, template_fits

Answer = bool | int

#: Container classes contains questions ask about, as IQUAD does.
CONTAINS_CLASSES: tuple[str, ...] = ("Fridge", "Cabinet", "GarbageCan", "Microwave")
#: The answers of each question type, which generation balances exactly.
ANSWERS: dict[str, tuple[Answer, ...]] = {
    "existence": (True, False),
    "counting": (0, 1, 2, 3),
    "contains": (True, False),
}
#: Questions per type in each split, as in IQUAD.
SPLIT_SIZES: dict[str, int] = {"train": 25_600, "seen": 800, "unseen": 640}

_BALANCE_STREAM = 7  # tells the answer-order stream apart from the episode stream


@dataclass(frozen=True)
class ParsedQuestion:
    type: str  # one of QUESTION_TYPES
    object: str  # small object class, e.g. "Mug"
    container: str | None  # IQUAD receptacle class, e.g. "Fridge"; None: the whole room


class Question(Protocol):
    """Anything naming a question's type, object and container (ParsedQuestion, IQAEpisode)."""

    @property
    def type(self) -> str: ...
    @property
    def object(self) -> str: ...
    @property
    def container(self) -> str | None: ...


@dataclass(frozen=True)
class IQAEpisode:
    scene: str
    seed: int  # spawn seed: (scene, seed) fixes the room's objects
    question: str
    type: str
    object: str
    container: str | None
    answer: Answer  # bool for existence and contains, 0..3 for counting


def _normalise(text: str) -> str:
    # Case, spacing, final punctuation and a/an do not change a question's meaning.
    words = re.sub(r"\s+", " ", text.strip().lower()).rstrip(" ?.!")
    return re.sub(r"\ban\b", "a", words)


@cache
def _questions_by_text() -> dict[str, ParsedQuestion]:
    """Every question the shipped templates can ask, normalised, to its meaning."""
    table: dict[str, ParsedQuestion] = {}
    for question_type, templates in load_templates().items():
        for template in templates:
            containers = IQUAD_RECEPTACLE_CLASSES if CONTAINER in template else (None,)
            for object_class in SMALL_OBJECT_CLASSES:
                for container in containers:
                    meaning = ParsedQuestion(question_type, object_class, container)
                    key = _normalise(render(template, object_class, container))
                    if table.setdefault(key, meaning) != meaning:
                        raise RuntimeError(f"templates make {key!r} ambiguous")
    return table


def parse_question(text: str) -> ParsedQuestion:
    """Type, object class and container class of an IQUAD question."""
    try:
        return _questions_by_text()[_normalise(text)]
    except KeyError:
        shown = text if len(text) <= 80 else text[:77] + "..."
        raise ValueError(f"not an IQUAD question: {shown!r}") from None


def answer_in(question: Question, contents: RoomContents) -> Answer:
    """The true answer to a question about a room with these contents."""
    count = contents.count(question.object, question.container)
    return count if question.type == "counting" else count > 0


def iqa_answer(question: Question | str, metadata: SceneMetadata) -> Answer:
    """The true answer in this scene state: exists / how many / whether inside a container class."""
    parsed = parse_question(question) if isinstance(question, str) else question
    return answer_in(parsed, RoomContents.from_metadata(metadata))


def _draw(question_type: str, rng: splits.EpisodeRandom, split: splits.Split) -> tuple[str, str, str | None]:
    """(room, object class, container class) of a question, uniformly among sensible ones."""
    scene = rng.choice(split.rooms)
    if question_type != "contains":
        return scene, rng.choice(SMALL_OBJECT_CLASSES), None
    return (scene, *rng.choice(_contains_pairs(scene)))


@cache
def _contains_pairs(scene: str) -> tuple[tuple[str, str], ...]:
    """(object, container) pairs a contains question may ask about in a room: only those
    that could be true there, so that the text alone says little about the answer."""
    return tuple(
        (object_class, container)
        for container in CONTAINS_CLASSES
        if container in splits.receptacle_classes(scene)
        for object_class in SMALL_OBJECT_CLASSES
        if object_class in CAN_CONTAIN[container]
    )


@cache
def _fitting_templates(question_type: str, object_class: str) -> tuple[str, ...]:
    return tuple(t for t in load_templates()[question_type] if template_fits(t, object_class))


def _episode(split: splits.Split, question_type: str, index: int, seed: int) -> IQAEpisode:
    type_code = QUESTION_TYPES.index(question_type)
    target = splits.balanced_choice(ANSWERS[question_type], seed, split.code, type_code, _BALANCE_STREAM, index)
    rng = splits.EpisodeRandom(seed, split.code, type_code, index)
    for _ in range(splits.DRAW_TRIES):
        scene, object_class, container = _draw(question_type, rng, split)
        question = ParsedQuestion(question_type, object_class, container)
        spawn_seed = splits.find_seed(rng, split, scene, lambda room: answer_in(question, room) == target)
        if spawn_seed is not None:
            text = render(rng.choice(_fitting_templates(question_type, object_class)), object_class, container)
            return IQAEpisode(scene, spawn_seed, text, question_type, object_class, container, target)
    raise RuntimeError(f"no room in split {split.name!r} gives answer {target!r} to a {question_type} question")


def iqa_episodes(
    split: str, question_type: str | None = None, count: int | None = None, seed: int = 0
) -> list[IQAEpisode]:
    """The first `count` episodes (default: all) of a split, for one question type or,
    when None, all three interleaved (existence, counting, contains, existence, ...).

    Deterministic in (split, question_type, seed); episode i is the same whatever
    `count` is, so evaluating N episodes generates only N.
    """
    chosen = splits.get_split(split)
    splits.check_seed(seed)
    if question_type is None:
        total = splits.check_count(count, len(QUESTION_TYPES) * SPLIT_SIZES[split], f"IQA split {split!r}")
        kinds = len(QUESTION_TYPES)
        return [_episode(chosen, QUESTION_TYPES[i % kinds], i // kinds, seed) for i in range(total)]
    if question_type not in QUESTION_TYPES:
        raise ValueError(f"unknown question type {question_type!r}; expected one of {', '.join(QUESTION_TYPES)}")
    total = splits.check_count(count, SPLIT_SIZES[split], f"IQA split {split!r} ({question_type})")
    return [_episode(chosen, question_type, i, seed) for i in range(total)]
