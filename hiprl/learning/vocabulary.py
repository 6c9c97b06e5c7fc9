"""The word vocabulary the Meta-Controller reads questions and tasks with.

Built deterministically, so every run builds the same one: for the kitchens'
tasks from the words of IQUAD's shipped training questions, the ontology's
class words and the VSP task phrasing; for EQA from every question its
templates can ask. A checkpoint stores its vocabulary, so a trained network keeps
reading text the way it was trained even if the data files change later.
"""

from __future__ import annotations

import csv
import gzip
import re
from dataclasses import dataclass
from functools import lru_cache

from hiprl.ontology import PLURAL, SINGULAR
from hiprl.resources import DATA_DIR

PAD = "<pad>"
UNKNOWN = "<unk>"
_QUESTION_FILES = ("existence.csv.gz", "counting.csv.gz", "contains.csv.gz")
# Words a VSP task's text may use beyond the class names ("Put a mug in the sink.").
_TASK_WORDS = ("put", "place", "move", "a", "an", "the", "in", "into", "on", "onto", "inside", "all")
_WORD = re.compile(r"[a-z0-9]+")


def tokenize(text: str) -> list[str]:
    """Lower-case words and digits; punctuation carries no meaning in templated text."""
    return _WORD.findall(text.lower())


@dataclass(frozen=True)
class Vocabulary:
    words: tuple[str, ...]  # index 0 is PAD, index 1 is UNKNOWN

    def __post_init__(self) -> None:
        if self.words[:2] != (PAD, UNKNOWN):
            raise ValueError(f"a vocabulary starts with {PAD!r} and {UNKNOWN!r}, not {self.words[:2]}")

    def __len__(self) -> int:
        return len(self.words)

    @property
    def _index(self) -> dict[str, int]:
        return _index_of(self.words)

    def encode(self, text: str) -> list[int]:
        """Token ids of a text (unknown words map to UNKNOWN; never empty)."""
        index = self._index
        ids = [index.get(word, 1) for word in tokenize(text)]
        return ids or [1]


@lru_cache(maxsize=8)
def _index_of(words: tuple[str, ...]) -> dict[str, int]:
    return {word: i for i, word in enumerate(words)}


@lru_cache(maxsize=1)
def default_vocabulary() -> Vocabulary:
    words: set[str] = set(_TASK_WORDS)
    for phrase in list(SINGULAR.values()) + list(PLURAL.values()):
        words.update(tokenize(phrase))
    for name in _QUESTION_FILES:
        with gzip.open(DATA_DIR / "iquad" / "questions" / "train" / name, "rt", newline="") as stream:
            for row in csv.DictReader(stream):
                words.update(tokenize(row["question"]))
    return Vocabulary((PAD, UNKNOWN) + tuple(sorted(words)))


@lru_cache(maxsize=1)
def eqa_vocabulary() -> Vocabulary:
    from hiprl.tasks.eqa import question_texts

    words = {word for text in question_texts() for word in tokenize(text)}
    return Vocabulary((PAD, UNKNOWN) + tuple(sorted(words)))


def task_vocabulary(task: str) -> Vocabulary:
    """The vocabulary a new network for `task` reads its text with (EQA's own; the kitchens' one)."""
    return eqa_vocabulary() if task == "eqa" else default_vocabulary()
