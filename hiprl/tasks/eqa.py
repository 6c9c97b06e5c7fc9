"""Embodied Question Answering on EQA V1's four question types, asked about the generated houses
of hiprl.sim.house_layout ("train": 648 houses, "unseen": 68).

    from hiprl.tasks.eqa import eqa_episodes, eqa_answer, parse_question

    episodes = eqa_episodes("unseen", count=200)   # EQAEpisode(house, seed, question, type, object_id, ...)
    episode = episodes[0]
    parse_question(episode.question)               # EQAQuestion(type, object, room, relation)
    simulator = HouseSimulator(episode.house)
    simulator.reset(episode.seed, pose=episode.start_pose)   # 10 actions from seeing the subject
    eqa_answer(episode, simulator.metadata()) == episode.answer

Question types and templates (EQA V1's; object classes are spoken with spaces for underscores):
- location: "what room is the <object> located in?"  answer: a room type;
- color: "what color is the <object>?"  answer: a colour name;
- color_room: "what color is the <object> in the <room>?"  answer: a colour name;
- relate: "what is <relation> the <object> in the <room>?"  answer: an object class, for EQA's
  prepositions of place (RELATIONS), as EQA's engine tells them apart: X is "on" Y when X's
  footprint overlaps Y's and X's bottom is at most ON_GAP over Y's top, and then Y is "below" X;
  X is "above" Y when it is higher than that over Y (a thing hung on the wall over a sofa), and
  then Y is "under" X; two objects standing on the floor of one room are "next to" each other
  when their footprints are at most NEXT_TO_GAP apart.

Which questions a house yields (EQA V1's rules): a question names one object. For location and
color its class occurs once in the house; for color_room and relate the room type names one room
(among the rooms holding objects, which is what the simulator's metadata can tell) and the class
occurs once in it; a relate question needs exactly one object so related to its subject. Per-type
BLACKLISTS drop classes whose question would say nothing: the location of a class that only one
room type holds (ROOM_FURNITURE) and the colour of a class whose colour the class fixes or whose
look is dominated by a fixed colour (a plant's foliage). Then the entropy filter, over the
training houses: a question text is kept only where it is asked in at least MIN_HOUSES training
houses and its answers there have an entropy of at least MIN_ANSWER_ENTROPY bits, so that no
answer is given away by the text alone. The same kept set filters both splits.

Splits: every kept question of every house of the split, in a seeded order, cut to EQA V1's
SPLIT_SIZES (7,129 training and 853 unseen questions) where the houses yield more. Episode i
is a pure function of (split, seed, i). Its start pose (start_pose_near: exactly
EQA_START_ACTIONS actions from a pose that sees the subject, by the shortest path on the house's
grid) is found on first use, so that generating a whole split stays cheap.
"""

from __future__ import annotations

import itertools
import math
import re
import textwrap
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cache, cached_property

from hiprl.sim.house_layout import (
    CLASS_COLOURS,
    COLOURS,
    HOUSE_SPLITS,
    OBJECT_CLASSES,
    ROOM_FURNITURE,
    ROOM_TYPES,
    HouseLayout,
    HouseObjectState,
    generate_house,
    load_house,
    path_length,
    start_pose_near,
)
from hiprl.sim.types import AgentPose, SceneMetadata
from hiprl.tasks import splits

QUESTION_TYPES: tuple[str, ...] = ("location", "color", "color_room", "relate")
ROOM_QUESTION_TYPES = frozenset({"color_room", "relate"})  # the types that name a room
RELATIONS: tuple[str, ...] = ("next to", "on", "below", "above", "under")
TEMPLATES: dict[str, str] = {
    "location": "what room is the {object} located in?",
    "color": "what color is the {object}?",
    "color_room": "what color is the {object} in the {room}?",
    "relate": "what is {relation} the {object} in the {room}?",
}
#: The answers each type can have; together the fixed answer vocabulary.
ANSWERS: dict[str, tuple[str, ...]] = {
    "location": ROOM_TYPES, "color": COLOURS, "color_room": COLOURS, "relate": OBJECT_CLASSES,
}
ANSWER_VOCABULARY: tuple[str, ...] = COLOURS + ROOM_TYPES + OBJECT_CLASSES

NEXT_TO_GAP = 0.25  # metres between two footprints; one grid step, so no agent fits between
ON_GAP = 0.05  # metres from a top to the bottom of a thing over it that still rests on it


def _room_types_holding(object_class: str) -> set[str]:
    return {room for room, furniture in ROOM_FURNITURE.items()
            if any(entry[0] == object_class for entry in furniture)}


_ONE_ROOM_CLASSES = tuple(c for c in OBJECT_CLASSES if len(_room_types_holding(c)) == 1)
_COLOUR_GIVEN_CLASSES = ("plant",) + tuple(c for c in OBJECT_CLASSES if len(CLASS_COLOURS[c]) == 1)
#: Classes never asked about, per question type.
BLACKLISTS: dict[str, tuple[str, ...]] = {
    "location": _ONE_ROOM_CLASSES, "color": _COLOUR_GIVEN_CLASSES, "color_room": _COLOUR_GIVEN_CLASSES,
    "relate": (),
}
MIN_HOUSES = 5  # training houses a question text must be asked in, to judge its answers at all
MIN_ANSWER_ENTROPY = 1.5  # bits; 1.58 is a fair choice among three answers

#: Questions in each split, as in EQA V1.
SPLIT_SIZES: dict[str, int] = {"train": 7_129, "unseen": 853}

_ORDER_STREAM, _START_STREAM = 11, 12  # EQA's random streams, apart from IQA's and VSP's
_START_SEEDS = 2**31


@dataclass(frozen=True)
class EQAQuestion:
    """What an EQA question asks, whatever its wording."""

    type: str  # one of QUESTION_TYPES
    object: str  # the subject's class, one of OBJECT_CLASSES
    room: str | None = None  # room type, for color_room and relate
    relation: str | None = None  # one of RELATIONS, for relate

    @property
    def text(self) -> str:
        return TEMPLATES[self.type].format(object=self.object.replace("_", " "), room=self.room,
                                           relation=self.relation)


@dataclass(frozen=True)
class EQAEpisode:
    house: str  # e.g. "house-unseen-3"
    seed: int  # start seed: (house, object_id, seed) fixes the start pose
    question: str
    type: str
    object_id: str  # the subject, e.g. "sofa|1"
    object: str  # its class
    room: str | None  # room type named by color_room and relate questions
    relation: str | None
    answer: str  # one of ANSWER_VOCABULARY

    @property
    def scene(self) -> str:
        """The house, by the name every task's episodes give their scene."""
        return self.house

    @cached_property
    def start_pose(self) -> AgentPose:
        """A horizon-0 pose exactly EQA_START_ACTIONS actions from seeing the subject."""
        return start_pose_near(load_house(self.house), self.object_id, self.seed)

    @cached_property
    def shortest_path_length(self) -> int:
        """Fewest actions from the start pose to a pose that sees the subject (for SPL)."""
        return path_length(load_house(self.house), self.start_pose, self.object_id)


class UnanswerableQuestion(ValueError):
    """The house holds no single object the question could be about."""


@dataclass(frozen=True)
class _Item:
    """One object as the questions see it, from a layout or from metadata alike."""

    object_id: str
    object_type: str
    colour: str
    room: str  # room id
    room_type: str
    box_min: tuple[float, float, float]
    box_max: tuple[float, float, float]


def _layout_items(layout: HouseLayout) -> tuple[_Item, ...]:
    return tuple(_Item(o.object_id, o.object_type, o.colour, o.room, layout.room(o.room).room_type, o.box_min,
                       o.box_max) for o in layout.objects)


def _metadata_items(metadata: SceneMetadata) -> tuple[_Item, ...]:
    objects = [o for o in metadata.objects if isinstance(o, HouseObjectState)]
    if not objects:
        raise ValueError(f"scene {metadata.scene!r} is not a house: its metadata has no house objects")
    return tuple(_Item(o.object_id, o.object_type, o.colour, o.room, o.room_type, o.box_min, o.box_max)
                 for o in objects)


def _check(question: EQAQuestion) -> None:
    if question.type not in QUESTION_TYPES:
        raise ValueError(f"unknown EQA question type {question.type!r}; "
                         f"expected one of {', '.join(QUESTION_TYPES)}")
    if question.object not in OBJECT_CLASSES:
        raise ValueError(f"unknown object class {question.object!r} in an EQA question")
    if question.room not in (ROOM_TYPES if question.type in ROOM_QUESTION_TYPES else (None,)):
        raise ValueError(f"an EQA {question.type} question names {question.room!r} as its room")
    if question.relation not in (RELATIONS if question.type == "relate" else (None,)):
        raise ValueError(f"an EQA {question.type} question names {question.relation!r} as its relation")


def _next_to(a: _Item, b: _Item) -> bool:
    gap_x = max(a.box_min[0] - b.box_max[0], b.box_min[0] - a.box_max[0], 0.0)
    gap_z = max(a.box_min[2] - b.box_max[2], b.box_min[2] - a.box_max[2], 0.0)
    on_floor = a.box_min[1] <= ON_GAP and b.box_min[1] <= ON_GAP
    return on_floor and a.room == b.room and math.hypot(gap_x, gap_z) <= NEXT_TO_GAP


def _height_over(upper: _Item, lower: _Item) -> float | None:
    """How far upper's bottom is over lower's top, where upper stands or hangs over lower (their
    footprints overlap, upper no lower than lower's top); None where it does not."""
    overlap = all(upper.box_min[k] < lower.box_max[k] and lower.box_min[k] < upper.box_max[k] for k in (0, 2))
    height = upper.box_min[1] - lower.box_max[1]
    return height if overlap and height >= 0.0 and upper.room == lower.room else None


def _relates(relation: str, subject: _Item, other: _Item) -> bool:
    """Whether `other` is a thing "what is <relation> the <subject>?" asks for."""
    if other is subject:
        return False
    if relation == "next to":
        return _next_to(subject, other)
    upper, lower = (other, subject) if relation in ("on", "above") else (subject, other)
    height = _height_over(upper, lower)
    if height is None:
        return False
    return height <= ON_GAP if relation in ("on", "below") else height > ON_GAP


def _subject(question: EQAQuestion, items: Sequence[_Item], scene: str) -> _Item:
    """The one object the question is about; UnanswerableQuestion where the house has no such one."""
    _check(question)
    word = question.object.replace("_", " ")
    if question.room is None:
        where, candidates = "", [i for i in items if i.object_type == question.object]
    else:
        rooms = {i.room for i in items if i.room_type == question.room}
        if len(rooms) != 1:
            raise UnanswerableQuestion(f"{scene} has {len(rooms)} rooms of type {question.room!r} holding "
                                       f"objects: 'the {question.room}' names no single room")
        where = f" in its {question.room}"
        candidates = [i for i in items if i.object_type == question.object and i.room in rooms]
    if len(candidates) != 1:
        held = "no" if not candidates else f"{len(candidates)}, not one,"
        raise UnanswerableQuestion(f"{scene} holds {held} {word}{where}")
    return candidates[0]


def _answer(question: EQAQuestion, subject: _Item, items: Sequence[_Item], scene: str) -> str:
    """The true answer about the subject; UnanswerableQuestion for a relation that does not
    single out one object."""
    if question.type == "location":
        return subject.room_type
    if question.type in ("color", "color_room"):
        return subject.colour
    neighbours = [i for i in items if _relates(question.relation, subject, i)]
    if len(neighbours) != 1:
        raise UnanswerableQuestion(f"{len(neighbours)} objects, not one, are {question.relation} "
                                   f"{subject.object_id} in {scene}")
    return neighbours[0].object_type


def _normalise(text: str) -> str:
    # Case, spacing and the final question mark do not change a question's meaning.
    return re.sub(r"\s+", " ", text.strip().lower()).rstrip(" ?")


@cache
def _questions_by_text() -> dict[str, EQAQuestion]:
    """Every question the templates can ask, normalised, to its meaning."""
    table: dict[str, EQAQuestion] = {}
    for question_type in QUESTION_TYPES:
        rooms = ROOM_TYPES if question_type in ROOM_QUESTION_TYPES else (None,)
        relations = RELATIONS if question_type == "relate" else (None,)
        for object_class, room, relation in itertools.product(OBJECT_CLASSES, rooms, relations):
            meaning = EQAQuestion(question_type, object_class, room, relation)
            if table.setdefault(_normalise(meaning.text), meaning) != meaning:
                raise RuntimeError(f"EQA templates make {meaning.text!r} ambiguous")
    return table


def question_texts() -> tuple[str, ...]:
    """Every question EQA's templates can ask, in a fixed order."""
    return tuple(meaning.text for meaning in _questions_by_text().values())


def parse_question(text: str) -> EQAQuestion:
    """Type, object class, room type (None where none) and relation of an EQA question."""
    meaning = _questions_by_text().get(_normalise(text))
    if meaning is None:
        shown = textwrap.shorten(text, width=80, placeholder="...")
        raise ValueError(f"not an EQA question: {shown!r} (types: {', '.join(QUESTION_TYPES)})")
    return meaning


def eqa_answer(question: EQAEpisode | EQAQuestion | str, metadata: SceneMetadata) -> str:
    """The true answer in this house state. An episode's subject is its object_id; a bare
    question's is the one object the question singles out in the metadata."""
    items = _metadata_items(metadata)
    if isinstance(question, EQAEpisode):
        meaning = EQAQuestion(question.type, question.object, question.room, question.relation)
        _check(meaning)
        subject = next((i for i in items if i.object_id == question.object_id), None)
        if subject is None or subject.object_type != question.object:
            raise ValueError(f"{metadata.scene} holds no {question.object} {question.object_id!r}")
    else:
        meaning = parse_question(question) if isinstance(question, str) else question
        subject = _subject(meaning, items, metadata.scene)
    return _answer(meaning, subject, items, metadata.scene)


def eqa_episode(house: str, question: str | EQAQuestion, seed: int = 0) -> EQAEpisode:
    """The episode asking `question` in `house` (a name such as "house-unseen-3"), starting
    from start seed `seed`; a clear ValueError for an unknown house, a question of no EQA type
    or one about an object the house does not single out."""
    splits.check_seed(seed)
    layout = load_house(house)
    meaning = parse_question(question) if isinstance(question, str) else question
    items = _layout_items(layout)
    subject = _subject(meaning, items, layout.scene)
    return EQAEpisode(layout.scene, seed, meaning.text, meaning.type, subject.object_id, meaning.object,
                      meaning.room, meaning.relation, _answer(meaning, subject, items, layout.scene))


# ---------------------------------------------------------------------------
# generation


@dataclass(frozen=True)
class AskedQuestion:
    """A question one house can ask: its meaning, subject and true answer."""

    house: str
    question: EQAQuestion
    object_id: str
    answer: str


def _possible_questions(items: Iterable[_Item]) -> list[EQAQuestion]:
    """Every question about an object's class (and room type), blacklists applied, sorted."""
    found = set()
    for item in items:
        found |= {EQAQuestion("location", item.object_type), EQAQuestion("color", item.object_type),
                  EQAQuestion("color_room", item.object_type, item.room_type)}
        found |= {EQAQuestion("relate", item.object_type, item.room_type, relation) for relation in RELATIONS}
    return sorted((q for q in found if q.object not in BLACKLISTS[q.type]), key=lambda q: q.text)


@cache
def _house_questions(split: str, index: int) -> tuple[AskedQuestion, ...]:
    """The questions house `index` of `split` singles an object out for, before entropy filtering."""
    layout = generate_house(index, split)
    items = _layout_items(layout)
    asked = []
    for question in _possible_questions(items):
        try:
            subject = _subject(question, items, layout.scene)
            answer = _answer(question, subject, items, layout.scene)
        except UnanswerableQuestion:
            continue
        asked.append(AskedQuestion(layout.scene, question, subject.object_id, answer))
    return tuple(asked)


def split_questions(split: str) -> Iterable[AskedQuestion]:
    """Every question the houses of a split ask, house by house, before the entropy filter."""
    for index in range(HOUSE_SPLITS[split]):
        yield from _house_questions(split, index)


@cache
def training_answers() -> dict[EQAQuestion, Counter[str]]:
    """Each question's answers over the training houses, one per house asking it."""
    answers: dict[EQAQuestion, Counter[str]] = {}
    for asked in split_questions("train"):
        answers.setdefault(asked.question, Counter())[asked.answer] += 1
    return answers


def answer_entropy(answers: Counter[str]) -> float:
    """Entropy in bits of an answer distribution given as counts."""
    total = sum(answers.values())
    return -sum(n / total * math.log2(n / total) for n in answers.values() if n)


def is_unpredictable(answers: Counter[str]) -> bool:
    """Whether a question with these training answers passes the entropy filter."""
    return sum(answers.values()) >= MIN_HOUSES and answer_entropy(answers) >= MIN_ANSWER_ENTROPY


@cache
def kept_questions() -> frozenset[EQAQuestion]:
    """The question meanings the entropy filter keeps."""
    return frozenset(q for q, answers in training_answers().items() if is_unpredictable(answers))


def language_only_answer(question: EQAQuestion | str) -> str:
    """The Language Only guess: the question's most frequent answer over the training houses
    (a question never asked there: its type's most frequent answer)."""
    meaning = parse_question(question) if isinstance(question, str) else question
    _check(meaning)
    answers = training_answers().get(meaning) or _type_answers()[meaning.type]
    return max(sorted(answers), key=answers.__getitem__)  # ties: the first answer alphabetically


@cache
def _type_answers() -> dict[str, Counter[str]]:
    totals = {question_type: Counter() for question_type in QUESTION_TYPES}
    for question, answers in training_answers().items():
        totals[question.type] += answers
    return totals


def _split_code(split: str) -> int:
    if split not in HOUSE_SPLITS:
        raise ValueError(f"unknown EQA split {split!r}; expected one of {', '.join(HOUSE_SPLITS)}")
    return tuple(HOUSE_SPLITS).index(split)


@cache
def _ordered_split(split: str, seed: int) -> tuple[AskedQuestion, ...]:
    """The split's kept questions in the seeded order, cut to SPLIT_SIZES."""
    kept = kept_questions()
    asked = [a for a in split_questions(split) if a.question in kept]
    order = splits.EpisodeRandom(seed, _ORDER_STREAM, _split_code(split)).order(len(asked))
    return tuple(asked[k] for k in order[: SPLIT_SIZES[split]])


def eqa_episodes(split: str, count: int | None = None, seed: int = 0) -> list[EQAEpisode]:
    """The first `count` episodes (default: all) of an EQA split ("train" or "unseen").

    Deterministic in (split, seed); episode i is the same whatever `count` is.
    """
    code = _split_code(split)
    split = tuple(HOUSE_SPLITS)[code]  # the plain name, also when given as the config's Split enum
    splits.check_seed(seed)
    chosen = _ordered_split(split, seed)
    total = splits.check_count(count, len(chosen), f"EQA split {split!r}")
    episodes = []
    for i, asked in enumerate(chosen[:total]):
        question = asked.question
        start_seed = splits.EpisodeRandom(seed, _START_STREAM, code, i).below(_START_SEEDS)
        episodes.append(EQAEpisode(asked.house, start_seed, question.text, question.type, asked.object_id,
                                   question.object, question.room, question.relation, asked.answer))
    return episodes
