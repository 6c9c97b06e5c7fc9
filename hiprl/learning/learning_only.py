"""Learning Only: the Meta-Controller's network over primitive actions, no Planner.

The paper's pure-learning baseline: the same inputs (object map from the
detector, question or task, current image) and network, choosing each
primitive action itself, plus Stop, which ends the episode (with the answer
head's answer for IQA). An interaction acts on the nearest object in view
within reach that it applies to (AI2-THOR's visible-object rule): Open/Close
on an openable receptacle, Pickup on a small object, Put into a receptacle.
The detector runs after every action so the object map keeps up.

Reward shaping, as the paper adds for this baseline: a bonus the first time an
object of the task's class is in view and the first time one is picked up,
on top of the success reward / failure penalty and a time penalty per action.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hiprl.controllers.navigator import NavigationConfig
from hiprl.learning.environment import MetaObservation
from hiprl.learning.kitchen_env import EpisodeConfig, KitchenEpisodeEnv
from hiprl.perception import Detector
from hiprl.planning import Planner
from hiprl.sim.interface import Simulator
from hiprl.sim.types import ACTIONS, INTERACTION_ACTIONS, ObjectState, SceneMetadata

STOP = "Stop"
PRIMITIVE_ACTIONS: tuple[str, ...] = ACTIONS + (STOP,)


@dataclass(frozen=True)
class ShapingConfig:
    object_seen: float = 0.1  # the first time an object of the task's class is in view
    object_picked_up: float = 0.3  # the first time one is held


@dataclass(frozen=True)
class LearningOnlyConfig:
    episode: EpisodeConfig = field(default_factory=lambda: EpisodeConfig(max_steps=500))
    shaping: ShapingConfig = field(default_factory=ShapingConfig)

    def feature_dim(self, answer_count: int) -> int:
        """The feature vector's length for a task with `answer_count` answers: last action,
        whether it succeeded, the Answerer's reading, budget used, holding something."""
        return len(PRIMITIVE_ACTIONS) + 1 + answer_count + 2


def interaction_target(action: str, metadata: SceneMetadata) -> ObjectState | None:
    """The object an interaction acts on: the nearest visible one it applies to."""
    held = metadata.held_object

    def applies(obj) -> bool:
        if action in ("OpenObject", "CloseObject"):
            return obj.is_receptacle and obj.openable and obj.is_open == (action == "CloseObject")
        if action == "PickupObject":
            return obj.pickupable and held is None
        return obj.is_receptacle and held is not None  # PutObject

    candidates = [obj for obj in metadata.objects if obj.visible and obj.object_id != held and applies(obj)]
    return min(candidates, key=lambda obj: obj.distance) if candidates else None


class LearningOnlyEnv(KitchenEpisodeEnv):
    """`reset(episode) -> observation`; `step(action, answer) -> observation, reward, done, info`,
    one primitive action (or Stop) a step."""

    actions = PRIMITIVE_ACTIONS

    def __init__(self, simulator_for: Callable[[str], Simulator], detector: Detector, navigation: NavigationConfig,
                 planner: Planner, config: LearningOnlyConfig = LearningOnlyConfig(), task: str = "iqa") -> None:
        super().__init__(simulator_for, detector, navigation, planner, config.episode, task)
        self.shaping = config.shaping
        self.feature_dim = config.feature_dim(len(self.interface.answers))

    def reset(self, episode: Any) -> MetaObservation:
        self.start(episode)
        self.last_action: str | None = None
        self.last_success = True
        self.seen_target = self.held_target = False
        self.steps = 0
        return self.observation()

    def step(self, action: int, answer: int | None = None) -> tuple[MetaObservation, float, bool, dict]:
        name = self.actions[action]
        self.steps += 1
        reward = -self.config.rewards.time_penalty
        acted = 0
        if name != STOP:
            needs_target = name in INTERACTION_ACTIONS
            target = interaction_target(name, self.sim.metadata()) if needs_target else None
            if needs_target and target is None:
                self.last_success = False  # nothing in view it applies to: no action taken
            else:
                result = self.run.actor.step(name, target.object_id if target is not None else None)
                self.last_success = result.success
                acted = 1
                self.run.observer.look()
                picked = target if name == "PickupObject" and result.success else None
                reward += self._shaping(picked)
        self.last_action = name
        info: dict[str, Any] = {"action": name, "primitive_steps": acted}
        done = name == STOP or self.run.actor.remaining <= 0
        observation = self.observation()
        if done:
            info["outcome"] = self.judge(answer, self.steps, "stopper" if name == STOP else "step_budget")
            reward += self.final_reward(info["outcome"])
        return observation, reward, done, info

    def _shaping(self, picked: ObjectState | None) -> float:
        """Bonuses for first seeing an object of the task's class and first picking one up."""
        target_class = self.episode.object
        bonus = 0.0
        if not self.seen_target and any(o.visible and o.iquad_type == target_class for o in self.sim.metadata().objects):
            self.seen_target = True
            bonus += self.shaping.object_seen
        if not self.held_target and picked is not None and picked.iquad_type == target_class:
            self.held_target = True
            bonus += self.shaping.object_picked_up
        return bonus

    def _features(self, reading: np.ndarray) -> np.ndarray:
        last = np.array([name == self.last_action for name in self.actions], dtype=np.float32)
        holding = self.run.actor.observation.held_object is not None
        return np.concatenate([last, [float(self.last_success)], reading,
                               [self.run.actor.steps / self.config.max_steps, float(holding)]]).astype(np.float32)
