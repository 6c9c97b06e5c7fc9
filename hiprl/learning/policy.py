"""A trained Meta-Controller (or Learning Only network) acting in an environment."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import torch

from hiprl.errors import ConfigError
from hiprl.learning.checkpoint import load_checkpoint, train_command
from hiprl.learning.environment import EpisodeJudgement, LearningEnv, MetaObservation
from hiprl.learning.network import MetaControllerNetwork, NetworkConfig, observation_inputs
from hiprl.learning.vocabulary import Vocabulary


@dataclass(frozen=True)
class Decision:
    action: int
    action_name: str
    answer: int | None  # index into the network's answers (IQA, EQA), else None
    answer_name: str | None


class Policy:
    """Acts from observations, carrying the image GRU's state through an episode.

    `greedy` takes the most probable action (reproducible); otherwise actions are
    sampled from a generator seeded by `seed` at each `reset`.
    """

    def __init__(self, network: MetaControllerNetwork, vocabulary: Vocabulary, task: str, kind: str,
                 greedy: bool = True, seed: int = 0) -> None:
        self.network = network.eval()
        self.vocabulary, self.task, self.kind = vocabulary, task, kind
        self.greedy, self.seed = greedy, seed
        self.reset()

    @property
    def config(self) -> NetworkConfig:
        return self.network.config

    @property
    def actions(self) -> tuple[str, ...]:
        return self.config.actions

    def reset(self, seed: int | None = None) -> None:
        self.hidden = self.network.initial_hidden()
        self.generator = torch.Generator().manual_seed(self.seed if seed is None else seed)

    def check(self, env: LearningEnv) -> None:
        """A one-line error when the environment offers other actions or map channels than trained on."""
        mismatch = self.config.mismatch(env)
        if mismatch is not None:
            raise ConfigError(f"this configuration's environment has {mismatch} of the {self.kind} checkpoint: "
                              f"train one for it with `{train_command(self.task, self.kind)}`")

    @torch.no_grad()
    def act(self, observation: MetaObservation) -> Decision:
        out = self.network(observation_inputs(observation, self.vocabulary), self.hidden)
        self.hidden = out.hidden
        probabilities = torch.softmax(out.policy_logits[0], dim=0)
        if self.greedy:
            action = int(probabilities.argmax())
        else:
            action = int(torch.multinomial(probabilities, 1, generator=self.generator))
        answer = int(out.answer_logits[0].argmax()) if out.answer_logits is not None else None
        return Decision(action, self.actions[action], answer,
                        self.config.answers[answer] if answer is not None else None)


def policy_from_checkpoint(contents: dict[str, Any], greedy: bool = True, seed: int = 0) -> Policy:
    network = MetaControllerNetwork(NetworkConfig.from_dict(contents["network"]))
    network.load_state_dict(contents["model"])
    return Policy(network, Vocabulary(tuple(contents["vocabulary"])), contents["task"], contents["kind"],
                  greedy=greedy, seed=seed)


def load_policy(path: str | Path, task: str | None = None, kind: str | None = None,
                greedy: bool = True, seed: int = 0) -> Policy:
    """The policy saved at `path` (a checkpoint file or a training output directory).

    Raises CheckpointError, one line naming the problem and the command that trains
    a fitting checkpoint, when it is missing or for another task/controller.
    """
    return policy_from_checkpoint(load_checkpoint(path, task=task, kind=kind), greedy=greedy, seed=seed)


class DecisionMaker(Protocol):
    """What picks the learner's actions in an episode: a trained Policy, or a scripted one."""

    def check(self, env: LearningEnv) -> None: ...

    def reset(self) -> None: ...

    def act(self, observation: MetaObservation) -> Decision: ...


def run_episode(env: LearningEnv, policy: DecisionMaker, episode: Any, max_steps: int = 10_000) -> EpisodeJudgement:
    """One episode of `policy` in `env`; the environment's own budgets end it first."""
    policy.check(env)
    policy.reset()
    observation = env.reset(episode)
    for _ in range(max_steps):
        decision = policy.act(observation)
        observation, _, done, info = env.step(decision.action, decision.answer)
        if done:
            return info["outcome"]
    raise RuntimeError(f"the environment did not end the episode within {max_steps} steps")
