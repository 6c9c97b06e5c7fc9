"""Language Only: the agent that answers from the question alone, without acting.

It is the SSPL baseline b: the accuracy the question's wording gives away. On
VSP it does nothing, so it never succeeds (every VSP task needs actions).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hiprl.controllers.agents import EpisodeOutcome
from hiprl.learning.language_only import DEFAULT_CHECKPOINT, LanguageOnlyModel


@dataclass
class LanguageOnlyAgent:
    checkpoint: str = str(DEFAULT_CHECKPOINT)
    _model: LanguageOnlyModel = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._model = LanguageOnlyModel.load(Path(self.checkpoint))

    def run_episode(self, sim: Any, task: Any, episode: Any) -> EpisodeOutcome:
        sim.reset(episode.seed)  # judged on the room as it starts: no action was taken
        question = getattr(episode, "question", None)
        answer = None if question is None else self._model.answer(question)
        return EpisodeOutcome(answer, 0, "answered" if question is not None else "stopped")
