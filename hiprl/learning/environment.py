"""What the learner sees of an environment, hierarchical or primitive.

Both HIP-RL's hierarchical environment (one step = one direct controller run to
its return) and Learning Only's primitive one (one step = one action) speak
this interface, so the A3C trainer and the evaluation policy serve both.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from hiprl.errors import ConfigError


@dataclass
class MetaObservation:
    """The network's inputs for one state."""

    object_map: np.ndarray  # (C, H, W) float32: the top-down detected-object map
    text: str  # the question (IQA, EQA) or task (VSP); the learner encodes it with its vocabulary
    image: np.ndarray  # (S, S, C) uint8: the current view (RGB; EQA adds its subject mask, 0 or 255)
    features: np.ndarray  # (F,) float32: what the controllers report (last status, the Answerer's reading, ...)
    answer_reading: np.ndarray | None = None  # (answers,) float32: the Answerer's one-hot, for the answer head


@dataclass(frozen=True)
class RewardConfig:
    success: float = 1.0  # the episode ends with the right answer / the goal achieved
    failure: float = -1.0  # it ends any other way
    time_penalty: float = 0.02  # per step of the learner (hierarchical step, or primitive for Learning Only)

    def __post_init__(self) -> None:
        if self.time_penalty < 0:
            raise ConfigError(f"time_penalty is a penalty: give it as a positive number, not {self.time_penalty}")


@dataclass
class EpisodeJudgement:
    """How a learning environment judged an episode (its `judge`), reported in
    `info["outcome"]` when the episode ends. An agent's whole-episode result is
    `hiprl.controllers.EpisodeOutcome`."""

    success: bool
    primitive_steps: int  # every primitive action: the paper's episode length
    learner_steps: int  # hierarchical steps (or primitive steps for Learning Only)
    ended_by: str  # "stopper", "step_budget" or "step_limit"
    answer: str | None = None  # IQA, EQA: the answer given (a name of the task's answers)
    true_answer: int | None = None  # IQA, EQA: index into the task's answers, the answer head's label
    details: dict[str, Any] = field(default_factory=dict)


class LearningEnv(Protocol):
    actions: tuple[str, ...]  # names of what `step` chooses between
    map_channels: int
    feature_dim: int
    image_channels: int

    def reset(self, episode: Any) -> MetaObservation: ...

    def step(self, action: int, answer: int | None = None) -> tuple[MetaObservation, float, bool, dict]:
        """`answer` (an index into the task's answers) is used only if the episode ends at this step.
        `info` holds "primitive_steps" (primitive actions this step took) and, when `done`,
        "outcome" (an EpisodeJudgement)."""
        ...


class EnvironmentFactory(Protocol):
    """Builds environments in training workers and says which episode comes next.

    Must pickle (workers are separate processes). `episode(worker, index)` is
    deterministic, so a resumed run draws exactly the episodes it would have.
    """

    def make_env(self, worker: int) -> LearningEnv: ...

    def episode(self, worker: int, index: int) -> Any: ...
