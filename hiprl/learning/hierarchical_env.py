"""HIP-RL's hierarchical environment: one step runs one direct controller until it returns.

The Meta-Controller picks among the configured direct controllers (by default
Planner, Explorer, Scanner, Stopper; an ablation drops one). The Planner plans
and acts until its goal holds or is impossible (or the episode's budget is
spent); the Explorer goes somewhere new and looks; the Scanner turns around at
three horizons looking every 90 degrees; the Stopper ends the episode, with
the answer head's answer for IQA and EQA. An episode also ends when the primitive
action budget or the hierarchical step limit is spent, and is judged the same
way (the answer given with the last decision, or whether the VSP goal holds).

Rewards: `rewards.success` or `rewards.failure` when the episode ends, minus
`rewards.time_penalty` every hierarchical step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hiprl.controllers.explorer import Explorer
from hiprl.controllers.navigator import NavigationConfig
from hiprl.controllers.scanner import Scanner
from hiprl.errors import ConfigError
from hiprl.learning.environment import MetaObservation
from hiprl.learning.kitchen_env import EpisodeConfig, KitchenEpisodeEnv
from hiprl.perception import Detector
from hiprl.planning import Planner
from hiprl.sim.interface import Simulator

DIRECT_CONTROLLERS: tuple[str, ...] = ("planner", "explorer", "scanner", "stopper")
#: Statuses the direct controllers return, in the order of the feature vector's one-hot.
STATUSES: tuple[str, ...] = (
    "goal_reached", "impossible", "budget_exhausted", "planner_failed", "done", "nothing_to_explore",
    "navigation_failed",
)


@dataclass(frozen=True)
class HierarchicalConfig:
    controllers: tuple[str, ...] = DIRECT_CONTROLLERS
    max_hierarchical_steps: int = 40
    episode: EpisodeConfig = field(default_factory=EpisodeConfig)

    def __post_init__(self) -> None:
        unknown = [c for c in self.controllers if c not in DIRECT_CONTROLLERS]
        if unknown:
            raise ConfigError(f"unknown direct controller(s) {unknown}; expected some of {list(DIRECT_CONTROLLERS)}")
        if "stopper" not in self.controllers:
            raise ConfigError("the controller set needs the stopper: it is how the Meta-Controller ends an episode")
        if len(set(self.controllers)) != len(self.controllers):
            raise ConfigError(f"controllers repeat: {list(self.controllers)}")
        if self.max_hierarchical_steps < 1:
            raise ConfigError(f"max_hierarchical_steps={self.max_hierarchical_steps}: must be at least 1")

    def feature_dim(self, answer_count: int) -> int:
        """The feature vector's length for a task with `answer_count` answers: last controller,
        how often each ran, last status (+ other), the Answerer's reading, 3 scalars."""
        return 2 * len(self.controllers) + len(STATUSES) + 1 + answer_count + 3


class HierarchicalEnv(KitchenEpisodeEnv):
    """`reset(episode) -> observation`; `step(controller, answer) -> observation, reward, done, info`."""

    def __init__(self, simulator_for: Callable[[str], Simulator], detector: Detector, navigation: NavigationConfig,
                 planner: Planner, config: HierarchicalConfig = HierarchicalConfig(), task: str = "iqa") -> None:
        super().__init__(simulator_for, detector, navigation, planner, config.episode, task)
        self.hierarchy = config
        self.actions = config.controllers
        self.feature_dim = config.feature_dim(len(self.interface.answers))

    def reset(self, episode: Any) -> MetaObservation:
        self.start(episode)
        self.explorer = Explorer(self.run.knowledge.view, self.run.actor, self.run.navigator, self.run.observer)
        self.scanner = Scanner(self.run.actor, self.run.observer)
        self.hierarchical_steps = 0
        self.invocations = dict.fromkeys(self.actions, 0)
        self.last_controller: str | None = None
        self.last_status: str | None = None
        return self.observation()

    def step(self, action: int, answer: int | None = None) -> tuple[MetaObservation, float, bool, dict]:
        if self.run is None:
            raise RuntimeError("step before reset")
        controller = self.actions[action]
        started = self.run.actor.steps
        self.hierarchical_steps += 1
        self.invocations[controller] += 1
        status = self._invoke(controller)
        self.last_controller, self.last_status = controller, status
        info: dict[str, Any] = {"controller": controller, "status": status,
                                "primitive_steps": self.run.actor.steps - started}
        if controller == "stopper":
            ended_by = "stopper"
        elif self.run.actor.remaining <= 0 or status == "budget_exhausted":
            ended_by = "step_budget"
        elif self.hierarchical_steps >= self.hierarchy.max_hierarchical_steps:
            ended_by = "step_limit"
        else:
            ended_by = None
        reward = -self.config.rewards.time_penalty
        observation = self.observation()
        if ended_by is not None:
            info["outcome"] = self.judge(answer, self.hierarchical_steps, ended_by)
            reward += self.final_reward(info["outcome"])
        return observation, reward, ended_by is not None, info

    def _invoke(self, controller: str) -> str:
        if controller == "stopper":
            return "done"
        if controller == "planner":
            return self.run.plan().status
        result = (self.explorer if controller == "explorer" else self.scanner).run()
        self.run.trace.append({"controller": controller, "status": result.status, "steps": result.steps,
                               "message": result.message})
        return result.status

    def _features(self, reading: np.ndarray) -> np.ndarray:
        last = np.array([name == self.last_controller for name in self.actions], dtype=np.float32)
        counts = np.array([self.invocations[name] for name in self.actions], dtype=np.float32) / 10.0
        status = np.zeros(len(STATUSES) + 1, dtype=np.float32)
        if self.last_status is not None:
            status[STATUSES.index(self.last_status) if self.last_status in STATUSES else len(STATUSES)] = 1.0
        scalars = np.array([self.run.actor.steps / self.config.max_steps,
                            self.hierarchical_steps / self.hierarchy.max_hierarchical_steps,
                            float(self.run.knowledge.view.held is not None)], dtype=np.float32)
        return np.concatenate([last, counts, status, reading, scalars])
