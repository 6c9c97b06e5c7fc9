"""The per-pixel class labels of the perception datasets and networks, for one vocabulary.

Label 0 is background (anything outside the vocabulary: walls, floors, the ceiling); labels 1..
are the vocabulary's classes in its order (hiprl.ontology). IQUAD's list is `IQUAD_CLASSES`
(13 small objects, 7 receptacle classes); EQA's is background, its 29 furniture classes and
`doorway`. A dataset's manifest and a network's weights carry their list, and the list tells
which vocabulary they were made for (`vocabulary_of_labels`).

Each simulator class names the vocabulary its scenes are labelled in (its `vocabulary`);
`simulator_vocabulary` reads it from a config's `_target_`, which is how `perception=learned`
knows the classes of the scenes it will see before it loads any weights.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence

from hiprl.errors import ConfigError
from hiprl.ontology import EQA, IQUAD, IQUAD_CLASSES, Vocabulary, class_of_instance

BACKGROUND = IQUAD_CLASSES[0]
#: The vocabularies hiprl labels scenes in, by name.
VOCABULARIES: dict[str, Vocabulary] = {vocabulary.name: vocabulary for vocabulary in (IQUAD, EQA)}


def label_classes(vocabulary: Vocabulary) -> tuple[str, ...]:
    """The class of each label: background, then the vocabulary's classes."""
    return (BACKGROUND, *vocabulary.classes)


def vocabulary_of_labels(classes: Sequence[str]) -> Vocabulary | None:
    """The vocabulary whose label list `classes` is; None when it is no vocabulary's."""
    return next((v for v in VOCABULARIES.values() if list(label_classes(v)) == list(classes)), None)


def class_in_vocabulary(instance_id: str, vocabulary: Vocabulary) -> str | None:
    """The vocabulary's class of a simulator id ("Cabinet|+00.68|+02.02|-02.46", "sofa|1"); None
    for an id outside it (the room's shell, or a class of another vocabulary)."""
    object_class = class_of_instance(instance_id)
    return object_class if object_class in vocabulary.classes else None


def describe_labels(vocabulary: Vocabulary) -> str:
    """How messages name a vocabulary's labels: "EQA's 31 classes"."""
    return f"{vocabulary.name.upper()}'s {len(label_classes(vocabulary))} classes"


def simulator_vocabulary(simulator: str) -> Vocabulary:
    """The vocabulary the simulator class at `simulator` (a config's `_target_`, such as
    "hiprl.sim.house.HouseSimulator") labels its scenes in."""
    module_name, _, name = simulator.rpartition(".")
    try:
        target = getattr(importlib.import_module(module_name), name)
    except (ImportError, AttributeError, ValueError) as error:
        raise ConfigError(f"cannot import the simulator {simulator!r} ({error})") from None
    vocabulary = getattr(target, "vocabulary", None)
    if not isinstance(vocabulary, Vocabulary):
        raise ConfigError(f"the simulator {simulator} does not say which classes its scenes are labelled in "
                          "(a `vocabulary` class attribute, hiprl.ontology.Vocabulary)")
    return vocabulary
