"""What a task shows the Meta-Controller's network and asks of its answer head.

The kitchens' tasks (IQA, VSP) and EQA's houses differ in three things the
network is built around, so they are fixed per task before any episode runs:

- the object map's classes: the scene vocabulary's (IQUAD's 20 classes in a
  kitchen, EQA's furniture and doorways in a house);
- the answers: the answer head's classes and the rule-based Answerer's reading
  in the feature vector (IQA: yes/no and counts 0..3; EQA: its fixed answer
  vocabulary of colours, room types and furniture classes; VSP has no answer
  head, and its reading stays IQA-sized and zero, as its checkpoints read it);
- EQA's extra image channel, the paper's Stopper input for EQA: where the
  current view shows the question's subject (the detections of its class,
  their 3D boxes projected into the image).

EQA's answer head also reads the rule-based Answerer's answer directly (a
skip into its logits): with 58 classes and one answer-labelled state an
episode, learning to copy it through the network takes more episodes than a
warm start has (measured: 45.5% on 200 unseen questions without the skip,
where the scripted teacher answers 84.5%).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

from hiprl.ontology import EQA, IQUAD, Vocabulary

#: IQA's answer classes: yes/no questions and counts 0..3.
IQA_ANSWERS: tuple[str, ...] = ("no", "yes", "0", "1", "2", "3")
#: Channels added to the knowledge state's object map: known free space, cells seen
#: at a detection, cells stood on, the agent's cell.
EXTRA_CHANNELS: tuple[str, ...] = ("free", "seen", "visited", "agent")


@dataclass(frozen=True)
class TaskInterface:
    name: str
    scene_vocabulary: Vocabulary  # the object map has a channel per class
    answers: tuple[str, ...]  # the answer head's classes and the Answerer reading's slots
    answer_head: bool  # whether the network answers (IQA, EQA) or only acts (VSP)
    subject_mask: bool = False  # EQA: a fourth image channel marks the question's subject in view
    # EQA: the Answerer's reading is added to the answer head's logits (learned gain), so the
    # Stopper starts from the detector's answer among 58 classes instead of learning to copy it.
    reading_skip: bool = False

    @property
    def map_classes(self) -> tuple[str, ...]:
        return self.scene_vocabulary.classes

    @property
    def map_channels(self) -> int:
        return len(self.map_classes) + len(EXTRA_CHANNELS)

    @property
    def image_channels(self) -> int:
        return 3 + int(self.subject_mask)

    def answer_index(self, value: Any) -> int:
        """The answer head's class of a true or given answer (IQA: bool for yes/no, an int for a
        count; EQA: the answer word)."""
        if isinstance(value, bool):  # before int: a bool is an int
            value = "yes" if value else "no"
        elif isinstance(value, int):
            value = str(value)
        return self.answers.index(value)

    def answer_value(self, index: int) -> Any:
        """The task's answer of an answer-head class (IQA: bool or int; EQA: the word)."""
        name = self.answers[index]
        if self.answers is not IQA_ANSWERS:
            return name
        return name == "yes" if name in ("yes", "no") else int(name)


@cache
def task_interface(task: str) -> TaskInterface:
    """The interface of task `task` ("iqa", "vsp" or "eqa")."""
    if task == "eqa":
        from hiprl.tasks.eqa import ANSWER_VOCABULARY

        return TaskInterface("eqa", EQA, ANSWER_VOCABULARY, answer_head=True, subject_mask=True, reading_skip=True)
    if task in ("iqa", "vsp"):
        return TaskInterface(task, IQUAD, IQA_ANSWERS, answer_head=task == "iqa")
    raise ValueError(f"no learning interface for task {task!r}; tasks: iqa, vsp, eqa")
