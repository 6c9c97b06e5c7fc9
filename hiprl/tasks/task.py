"""The tasks as the runner uses them: a split's episodes, and how an episode is scored.

`conf/task/iqa.yaml`, `conf/task/vsp.yaml` and `conf/task/eqa.yaml` build these. A
new task is a class with the same members.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from hiprl.sim.types import SceneMetadata
from hiprl.tasks.eqa import QUESTION_TYPES as EQA_QUESTION_TYPES
from hiprl.tasks.eqa import EQAEpisode, eqa_episodes
from hiprl.tasks.iqa import IQAEpisode, iqa_episodes
from hiprl.tasks.metrics import EpisodeRecord
from hiprl.tasks.templates import QUESTION_TYPES
from hiprl.tasks.vsp import VSPEpisode, vsp_episodes, vsp_success


def same_answer(given: Any, truth: Any) -> bool:
    """Answers match in type and value: True is not the count 1, nor None a "no"."""
    return given is not None and type(given) is type(truth) and given == truth


@dataclass
class IQATask:
    """Interactive Question Answering on IQUAD's question types."""

    name: ClassVar[str] = "iqa"
    text_field: ClassVar[str] = "question"  # episodes.jsonl's key for the episode's words
    question_type: str | None = None  # one of existence, counting, contains; None: all three interleaved

    def __post_init__(self) -> None:
        if self.question_type is not None and self.question_type not in QUESTION_TYPES:
            raise ValueError(f"task.question_type={self.question_type!r}: expected one of "
                             f"{', '.join(QUESTION_TYPES)} or null")

    def episodes(self, split: str, count: int | None = None, seed: int = 0) -> list[IQAEpisode]:
        return iqa_episodes(split, question_type=self.question_type, count=count, seed=seed)

    def score(self, episode: IQAEpisode, outcome: Any, metadata: SceneMetadata) -> EpisodeRecord:
        return EpisodeRecord(episode.scene, episode.seed, episode.question, outcome.answer, episode.answer,
                             same_answer(outcome.answer, episode.answer), outcome.length, None)


@dataclass
class VSPTask:
    """Visual Semantic Planning: put an object of a class into a receptacle of a class."""

    name: ClassVar[str] = "vsp"
    text_field: ClassVar[str] = "task"

    def episodes(self, split: str, count: int | None = None, seed: int = 0) -> list[VSPEpisode]:
        return vsp_episodes(split, count=count, seed=seed)

    def score(self, episode: VSPEpisode, outcome: Any, metadata: SceneMetadata) -> EpisodeRecord:
        return EpisodeRecord(episode.scene, episode.seed, episode.task, None, None,
                             vsp_success(episode, metadata), outcome.length, None)


@dataclass
class EQATask:
    """Embodied Question Answering on EQA V1's question types, in the generated houses
    (simulator=house); an answer is right when it is the subject's true colour, room type or
    neighbour's class."""

    name: ClassVar[str] = "eqa"
    text_field: ClassVar[str] = "question"
    question_type: str | None = None  # one of location, color, color_room, relate; None: all of them

    def __post_init__(self) -> None:
        if self.question_type is not None and self.question_type not in EQA_QUESTION_TYPES:
            raise ValueError(f"task.question_type={self.question_type!r}: expected one of "
                             f"{', '.join(EQA_QUESTION_TYPES)} or null")

    def episodes(self, split: str, count: int | None = None, seed: int = 0) -> list[EQAEpisode]:
        if self.question_type is None:
            return eqa_episodes(split, count=count, seed=seed)
        chosen = [e for e in eqa_episodes(split, seed=seed) if e.type == self.question_type]
        return chosen if count is None else chosen[:count]

    def score(self, episode: EQAEpisode, outcome: Any, metadata: SceneMetadata) -> EpisodeRecord:
        return EpisodeRecord(episode.house, episode.seed, episode.question, outcome.answer, episode.answer,
                             same_answer(outcome.answer, episode.answer), outcome.length, None)
