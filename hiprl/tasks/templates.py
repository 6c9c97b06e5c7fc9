"""IQUAD's question templates: derived from its training questions, shipped as data.

Each IQUAD question is a template with the object's word (singular or plural,
from hiprl.ontology) and, for contains questions, the container's word filled
in. `derive_templates` recovers the templates from IQUAD's CSVs by putting the
placeholders back; `python -m hiprl.tasks.derive_templates` rewrites the shipped
`hiprl/data/iquad_templates.json` from `hiprl/data/iquad/questions/train`.
Everything else reads the shipped file through `load_templates`.

Templates keep their articles ("a {object}" or "an {object}"), as IQUAD wrote
them: a template fits an object only when its article fits the object's word.
"""

from __future__ import annotations

import csv
import gzip
import json
import re
from collections.abc import Iterable
from functools import cache
from pathlib import Path

from hiprl.ontology import IQUAD_CLASSES, IQUAD_ROOM_CONTAINER_ID, PLURAL, SINGULAR
from hiprl.resources import DATA_DIR

QUESTION_TYPES: tuple[str, ...] = ("existence", "counting", "contains")

OBJECT = "{object}"
OBJECTS = "{objects}"
CONTAINER = "{container}"

TEMPLATES_PATH = DATA_DIR / "iquad_templates.json"
IQUAD_QUESTIONS_DIR = DATA_DIR / "iquad" / "questions" / "train"


def indefinite_article(word: str) -> str:
    """IQUAD's article for a singular word: "an" before a vowel, else "a"."""
    return "an" if word[0] in "aeiou" else "a"


def template_fits(template: str, object_class: str) -> bool:
    """Whether the template's article before {object} suits the object's word."""
    match = re.search(r"\b(an?) \{object\}", template)
    return match is None or match.group(1) == indefinite_article(SINGULAR[object_class])


def render(template: str, object_class: str, container_class: str | None = None) -> str:
    """The question a template asks about an object class (and container class)."""
    text = template.replace(OBJECTS, PLURAL[object_class]).replace(OBJECT, SINGULAR[object_class])
    if CONTAINER in template:
        if container_class is None:
            raise ValueError(f"template {template!r} needs a container class")
        text = text.replace(CONTAINER, SINGULAR[container_class])
    return text


def iquad_rows(questions_dir: Path = IQUAD_QUESTIONS_DIR) -> Iterable[tuple[str, dict[str, str]]]:
    """(question type, CSV row) for every IQUAD training question, type by type."""
    for question_type in QUESTION_TYPES:
        with gzip.open(questions_dir / f"{question_type}.csv.gz", "rt", newline="") as file:
            for row in csv.DictReader(file):
                yield question_type, row


def row_classes(row: dict[str, str]) -> tuple[str, str | None]:
    """(object class, container class or None for the whole room) of a CSV row."""
    container_id = int(row["container_id"])
    container = None if container_id == IQUAD_ROOM_CONTAINER_ID else IQUAD_CLASSES[container_id]
    return IQUAD_CLASSES[int(row["object_id"])], container


def _template_of(question: str, object_class: str, container_class: str | None) -> str:
    # One pass over all three words, longest first, so that a filled-in
    # placeholder is never matched again (the object class Container's word
    # is "container").
    placeholders = {PLURAL[object_class]: OBJECTS, SINGULAR[object_class]: OBJECT}
    if container_class is not None:
        placeholders[SINGULAR[container_class]] = CONTAINER
    pattern = "|".join(re.escape(word) for word in sorted(placeholders, key=len, reverse=True))
    template = re.sub(rf"\b({pattern})\b", lambda match: placeholders[match.group(1)], question)
    if (CONTAINER in template) != (container_class is not None) or OBJECT not in template and OBJECTS not in template:
        raise ValueError(f"IQUAD question {question!r} does not name its object/container")
    return template


def derive_templates(questions_dir: Path = IQUAD_QUESTIONS_DIR) -> dict[str, list[str]]:
    """Every distinct template of IQUAD's training questions, per type, sorted."""
    templates: dict[str, set[str]] = {question_type: set() for question_type in QUESTION_TYPES}
    for question_type, row in iquad_rows(questions_dir):
        templates[question_type].add(_template_of(row["question"], *row_classes(row)))
    return {question_type: sorted(found) for question_type, found in templates.items()}


@cache
def load_templates() -> dict[str, tuple[str, ...]]:
    """The shipped templates, per question type."""
    with open(TEMPLATES_PATH) as file:
        shipped = json.load(file)
    return {question_type: tuple(shipped[question_type]) for question_type in QUESTION_TYPES}
