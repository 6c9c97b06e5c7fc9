"""A contextual two-armed bandit in the learner's interface, for the A3C update math only.

At each of `length` steps the object map lights channel k and action k is the
right choice; the episode ends after `length` steps with the success reward
when every choice was right, the failure penalty otherwise. It needs no
simulator, so tests of the update rule, checkpoints and resume run in seconds.
It is not an environment users train on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiprl.learning.environment import EpisodeJudgement, MetaObservation, RewardConfig
from hiprl.learning.policy import Decision

IMAGE_SIZE = 16


class BanditEnv:
    actions = ("left", "right")
    map_channels = 2
    feature_dim = 0
    image_channels = 3

    def __init__(self, length: int = 1, rewards: RewardConfig | None = None) -> None:
        self.length, self.rewards = length, rewards or RewardConfig()

    def _observation(self) -> MetaObservation:
        grid = np.zeros((2, 3, 3), dtype=np.float32)
        grid[self.correct[self.steps]] = 1.0
        return MetaObservation(grid, "put a mug in the sink", np.zeros((IMAGE_SIZE, IMAGE_SIZE, 3), np.uint8),
                              np.zeros(0, np.float32))

    def reset(self, episode: int) -> MetaObservation:
        self.correct = np.random.default_rng(episode).integers(2, size=self.length + 1)
        self.steps, self.right = 0, 0
        return self._observation()

    def step(self, action: int, answer: int | None = None):
        self.right += int(action == self.correct[self.steps])
        self.steps += 1
        reward = -self.rewards.time_penalty
        info = {"primitive_steps": 1}
        done = self.steps == self.length
        if done:
            success = self.right == self.length
            reward += self.rewards.success if success else self.rewards.failure
            info["outcome"] = EpisodeJudgement(success=success, primitive_steps=self.steps,
                                             learner_steps=self.steps, ended_by="stopper")
        return self._observation(), reward, done, info


@dataclass(frozen=True)
class BanditFactory:
    length: int = 1
    seed: int = 0

    def make_env(self, worker: int) -> BanditEnv:
        return BanditEnv(self.length)

    def episode(self, worker: int, index: int) -> int:
        return int(np.random.SeedSequence([self.seed, worker, index]).generate_state(1)[0])


class BanditTeacher:
    """Always right: a teacher for the imitation machinery (it reads the bandit's answer key)."""

    def __init__(self, env: BanditEnv) -> None:
        self.env = env

    def check(self, env: BanditEnv) -> None:
        assert env is self.env

    def reset(self) -> None:
        pass

    def act(self, observation: MetaObservation) -> Decision:
        action = int(self.env.correct[self.env.steps])
        return Decision(action, BanditEnv.actions[action], None, None)
