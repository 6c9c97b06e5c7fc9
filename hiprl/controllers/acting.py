"""The one door to the simulator: every primitive action goes through an `Actor`,
which counts it against the episode's budget and times it."""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Sequence
from contextlib import contextmanager
from dataclasses import dataclass

from hiprl.sim.interface import Simulator
from hiprl.sim.types import Action, AgentPose, Observation, StepResult


class BudgetExhausted(Exception):
    """Raised by `Actor.step` once the episode's primitive-action budget is spent.
    Controllers turn it into a status; it never leaves an agent."""


@dataclass(frozen=True)
class ControllerResult:
    """What a direct controller reports back when it returns control: a status
    its caller can act on, and the primitive steps it took."""

    status: str
    steps: int
    message: str = ""


class Actor:
    """Steps a simulator for one episode: counts primitive actions, keeps the
    latest observation, and accumulates wall time by activity."""

    def __init__(self, sim: Simulator, budget: int):
        if budget < 0:
            raise ValueError(f"step budget must be non-negative, got {budget}")
        self.sim = sim
        self.budget = budget
        self.steps = 0
        self.seconds: dict[str, float] = defaultdict(float)
        self.observation: Observation | None = None

    @property
    def remaining(self) -> int:
        return self.budget - self.steps

    @property
    def pose(self):
        return self.observation.pose

    @contextmanager
    def timed(self, activity: str):
        start = time.perf_counter()
        try:
            yield
        finally:
            self.seconds[activity] += time.perf_counter() - start

    def reset(self, seed: int, pose: AgentPose | None = None) -> Observation:
        """Start the episode, at `pose` if given (else the simulator's seeded start); nothing is
        rendered (the first look asks for what it needs)."""
        with self.timed("simulator"):
            self.observation = self.sim.reset(seed=seed, pose=pose, modalities=())
        return self.observation

    def step(self, name: str, object_id: str | None = None, modalities: Sequence[str] = (),
             point: tuple[float, float] | None = None) -> StepResult:
        """One primitive action; an interaction names its target by `object_id` or by image `point`."""
        if self.steps >= self.budget:
            raise BudgetExhausted(f"step budget of {self.budget} primitive actions spent")
        self.steps += 1
        with self.timed("simulator"):
            result = self.sim.step(Action(name, object_id, point), modalities=tuple(modalities))
        self.observation = result.observation
        return result

    def observe(self, modalities: Sequence[str]) -> Observation:
        """Render the current view (not an action: costs no step)."""
        with self.timed("rendering"):
            self.observation = self.sim.observe(tuple(modalities))
        return self.observation

    def view(self, modalities: Sequence[str]) -> Observation:
        """The current view with `modalities`: the latest observation when it holds them all,
        else a fresh render. Every action replaces the latest observation, so one that holds
        them was rendered in this very state, and renders are deterministic: the same picture
        (its arrays shared, not copied: read them, do not write them)."""
        latest = self.observation
        if latest is not None and all(getattr(latest, modality) is not None for modality in modalities):
            return latest
        return self.observe(modalities)
