"""A scripted Meta-Controller and behaviour cloning of it: the optional warm start of A3C.

A3C from scratch has to luck into a working controller sequence before it can
improve on it (the paper's own point about pure RL): in our kitchens a uniform
choice among the four direct controllers ends a VSP episode with success about
one time in twenty, and stopping at once is a local optimum it falls into
easily. The scripted sequence below is what the hierarchy does with no learning
at all: Scanner, Planner, then up to `rounds` rounds of Explorer, Scanner,
Planner while the Planner has not reached its goal (on EQA: or the Answerer has
no answer yet), then the Stopper (for IQA and EQA with the rule-based Answerer's
reading). Cloning it (`imitation.episodes > 0`
in the training settings) gives A3C a policy that already succeeds, the way
EQA's navigator is pretrained by imitation before its policy-gradient stage.
With `imitation.episodes: 0` (the default) `mode=train` is the paper's A3C alone.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch
from torch.nn import functional as F
from tqdm import tqdm

from hiprl.errors import ConfigError
from hiprl.learning.a3c import discounted_returns
from hiprl.learning.environment import EnvironmentFactory, EpisodeJudgement, MetaObservation
from hiprl.learning.network import MetaControllerNetwork, answer_loss, observation_inputs
from hiprl.learning.policy import Decision, DecisionMaker
from hiprl.learning.vocabulary import Vocabulary

SCRIPT_OPENING: tuple[str, ...] = ("scanner", "planner")
SCRIPT_ROUND: tuple[str, ...] = ("explorer", "scanner", "planner")


class ScriptedMetaController:
    """The fixed controller sequence, acting in a HierarchicalEnv through the Policy interface.

    It reads what the environment's controllers reported (the last controller and
    its status, the Answerer's reading), so it is bound to one environment. Direct
    controllers an ablation drops are left out of the sequence.
    """

    def __init__(self, env: Any, rounds: int = 3) -> None:
        if rounds < 0:
            raise ConfigError(f"rounds={rounds}: the scripted sequence needs zero or more rounds")
        self.env = env
        self.actions = tuple(env.actions)
        wanted = SCRIPT_OPENING + SCRIPT_ROUND * rounds
        self.sequence = [name for name in wanted if name in self.actions]
        self.reset()

    def check(self, env: Any) -> None:
        if env is not self.env:
            raise ValueError("a ScriptedMetaController acts only in the environment it was built for")

    def reset(self) -> None:
        self.position = 0

    def act(self, observation: MetaObservation) -> Decision:
        reading = self.env.answerer_reading()
        answer = int(reading.argmax()) if self.env.has_question else None
        goal_reached = self.env.last_controller == "planner" and self.env.last_status == "goal_reached"
        # EQA's goal also holds once every doorway seen was looked through: without an answer
        # from the Answerer that is no reason to stop (an IQA question always has one).
        answerable = not self.env.has_question or bool(reading.any())
        if (goal_reached and answerable) or self.position >= len(self.sequence):
            name = "stopper"
        else:
            name = self.sequence[self.position]
            self.position += 1
        answers = self.env.interface.answers
        return Decision(self.actions.index(name), name, answer, answers[answer] if answer is not None else None)


@dataclass
class Demonstration:
    """One episode of a teacher: the states it saw, what it chose, what it was paid."""

    observations: list[MetaObservation]
    actions: list[int]
    rewards: list[float]
    outcome: EpisodeJudgement

    def returns(self, discount: float) -> list[float]:
        return discounted_returns(self.rewards, discount)


def demonstrate(env: Any, teacher: DecisionMaker, episode: Any) -> Demonstration:
    """Run `teacher` for one episode of `env`, recording every decision."""
    teacher.reset()
    observation = env.reset(episode)
    observations, actions, rewards = [], [], []
    while True:
        decision = teacher.act(observation)
        observations.append(observation)
        actions.append(decision.action)
        observation, reward, done, info = env.step(decision.action, decision.answer)
        rewards.append(float(reward))
        if done:
            return Demonstration(observations, actions, rewards, info["outcome"])


@dataclass(frozen=True)
class ImitationConfig:
    episodes: int = 0  # scripted demonstrations to clone before A3C; 0: A3C from scratch (the paper)
    rounds: int = 3  # Explorer-Scanner-Planner rounds of the scripted sequence
    epochs: int = 4  # passes over the demonstrations
    learning_rate: float = 5e-4
    value_coef: float = 0.5  # the value head regresses the demonstrations' discounted returns
    answer_coef: float = 1.0  # the answer head's cross entropy on each demonstration's last state (IQA)
    max_grad_norm: float = 40.0

    def __post_init__(self) -> None:
        for name in ("episodes", "rounds"):
            if getattr(self, name) < 0:
                raise ConfigError(f"imitation.{name}={getattr(self, name)}: must be zero or more")
        if self.epochs < 1:
            raise ConfigError(f"imitation.epochs={self.epochs}: must be at least 1")
        if self.learning_rate <= 0:
            raise ConfigError(f"imitation.learning_rate={self.learning_rate}: must be positive")


Teacher = Callable[[Any], DecisionMaker]  # builds the teacher bound to one environment
_demonstrator: dict[str, Any] = {}  # this process's factory, environment and teacher


def _start_demonstrator(factory: EnvironmentFactory, teacher_for: Teacher) -> None:
    env = factory.make_env(0)
    _demonstrator.update(factory=factory, env=env, teacher=teacher_for(env))


def _demonstrate(index: int) -> Demonstration:
    state = _demonstrator
    return demonstrate(state["env"], state["teacher"], state["factory"].episode(0, index))


def collect_demonstrations(factory: EnvironmentFactory, teacher_for: Teacher, count: int, workers: int = 1,
                           progress: bool = False) -> list[Demonstration]:
    """The teacher's demonstrations of the factory's first `count` episodes (worker 0's), in
    order, made in `workers` processes (everything must pickle)."""
    bar = tqdm(total=count, desc="demonstrations", unit="ep", disable=not progress)
    demonstrations: list[Demonstration] = []
    try:
        if workers == 1:
            _start_demonstrator(factory, teacher_for)
            for index in range(count):
                demonstrations.append(_demonstrate(index))
                bar.update()
        else:
            import torch.multiprocessing as mp

            with mp.get_context("spawn").Pool(workers, initializer=_start_demonstrator,
                                               initargs=(factory, teacher_for)) as pool:
                for demonstration in pool.imap(_demonstrate, range(count)):
                    demonstrations.append(demonstration)
                    bar.update()
    finally:
        _demonstrator.clear()
        bar.close()
    return demonstrations


def clone(network: MetaControllerNetwork, vocabulary: Vocabulary, demonstrations: list[Demonstration],
          config: ImitationConfig, discount: float, seed: int = 0) -> list[dict[str, float]]:
    """Fit `network` (in place) to the demonstrations: cross entropy of the policy on the
    teacher's choices, the value on the discounted returns, and (IQA) the answer head on
    each episode's last state. One optimiser step per episode, episodes shuffled per
    epoch by `seed`. Returns each epoch's mean losses and the policy's agreement with
    the teacher."""
    optimizer = torch.optim.Adam(network.parameters(), lr=config.learning_rate)
    generator = np.random.default_rng(seed)
    network.train()
    history = []
    for epoch in range(config.epochs):
        sums = {"policy_loss": 0.0, "value_loss": 0.0, "answer_loss": 0.0, "agreement": 0.0}
        states = answered = 0
        for index in generator.permutation(len(demonstrations)):
            demo = demonstrations[index]
            hidden = network.initial_hidden()
            returns = demo.returns(discount)
            policy_terms, value_terms = [], []
            for observation, action, target in zip(demo.observations, demo.actions, returns):
                out = network(observation_inputs(observation, vocabulary), hidden)
                hidden = out.hidden
                policy_terms.append(F.cross_entropy(out.policy_logits, torch.tensor([action])))
                value_terms.append(0.5 * (out.value[0] - target) ** 2)
                sums["agreement"] += float(int(out.policy_logits.argmax()) == action)
            policy, value = torch.stack(policy_terms).sum(), torch.stack(value_terms).sum()
            loss = policy + config.value_coef * value
            if demo.outcome.true_answer is not None and out.answer_logits is not None:
                answer = answer_loss(out.answer_logits, demo.outcome.true_answer)
                loss = loss + config.answer_coef * answer
                sums["answer_loss"] += answer.item()
                answered += 1
            optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(network.parameters(), config.max_grad_norm)
            optimizer.step()
            sums["policy_loss"] += policy.item()
            sums["value_loss"] += value.item()
            states += len(demo.actions)
        history.append({
            "epoch": epoch + 1,
            "policy_loss": sums["policy_loss"] / states, "value_loss": sums["value_loss"] / states,
            "answer_loss": sums["answer_loss"] / answered if answered else None,
            "agreement": sums["agreement"] / states,
        })
    network.eval()
    return history


def imitation_summary(demonstrations: list[Demonstration], history: list[dict[str, float]],
                      seconds: float) -> dict[str, Any]:
    """What imitation.json records of a warm start."""
    return {
        "episodes": len(demonstrations),
        "hierarchical_steps": sum(len(d.actions) for d in demonstrations),
        "environment_steps": sum(d.outcome.primitive_steps for d in demonstrations),
        "teacher_success": float(np.mean([d.outcome.success for d in demonstrations])) if demonstrations else None,
        "epochs": history,
        "wall_seconds": round(seconds, 1),
    }


def warm_start(network: MetaControllerNetwork, vocabulary: Vocabulary, factory: EnvironmentFactory,
               config: ImitationConfig, discount: float, workers: int, seed: int,
               progress: bool = False) -> dict[str, Any]:
    """Collect the scripted demonstrations and clone them into `network`; returns the summary."""
    started = time.perf_counter()
    teacher_for = functools.partial(ScriptedMetaController, rounds=config.rounds)
    demonstrations = collect_demonstrations(factory, teacher_for, config.episodes, workers, progress)
    history = clone(network, vocabulary, demonstrations, config, discount, seed)
    return imitation_summary(demonstrations, history, time.perf_counter() - started)
