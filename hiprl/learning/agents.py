"""The agents of the learning package the runner evaluates: HIP-RL (`controller=hiprl`) and
Learning Only (`controller=learning_only`), each acting from a trained checkpoint, the
hierarchy under its scripted Meta-Controller (`controller=scripted`), which needs none, and
Language Only (`controller=language_only`), which answers from the question alone.

All have the runner's agent interface, `run_episode(sim, task, episode) ->
EpisodeOutcome`. Without a `checkpoint` the learned ones use the one shipped for the
task (`hiprl/learning/checkpoints/<controller>_<task>.pt`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hiprl.controllers.agents import EpisodeOutcome
from hiprl.controllers.navigator import NavigationConfig
from hiprl.errors import ConfigError
from hiprl.learning.environment import RewardConfig
from hiprl.learning.hierarchical_env import DIRECT_CONTROLLERS, HierarchicalConfig, HierarchicalEnv
from hiprl.learning.imitation import ScriptedMetaController
from hiprl.learning.kitchen_env import EpisodeConfig
from hiprl.learning.language_only import DEFAULT_CHECKPOINT, LanguageOnlyModel
from hiprl.learning.learning_only import LearningOnlyConfig, LearningOnlyEnv
from hiprl.learning.policy import Policy, load_policy, run_episode
from hiprl.learning.task_interface import task_interface
from hiprl.perception import Detector, GroundTruthDetector
from hiprl.planning import Planner, get_planner
from hiprl.sim.interface import Simulator
from hiprl.tasks.eqa import EQAEpisode
from hiprl.tasks.eqa import language_only_answer as eqa_language_only_answer

CHECKPOINTS_DIR = Path(__file__).resolve().parent / "checkpoints"


def shipped_checkpoint(kind: str, task: str) -> Path:
    return CHECKPOINTS_DIR / f"{kind}_{task}.pt"


def agent_outcome(env: Any, judgement: Any, started: float) -> EpisodeOutcome:
    """The runner's EpisodeOutcome of an episode a learning environment judged."""
    interface = env.interface
    answer = None
    if judgement.answer is not None:
        answer = interface.answer_value(interface.answers.index(judgement.answer))
    seconds = {k: round(v, 4) for k, v in env.run.actor.seconds.items()}
    seconds["total"] = round(time.perf_counter() - started, 4)
    return EpisodeOutcome(answer, judgement.primitive_steps, judgement.ended_by, judgement.details["trace"], seconds,
                          env.run.knowledge.view)


@dataclass
class _KitchenEpisodeAgent:
    """What every agent here sets up the same way: the components and budgets of a kitchen
    episode in a learning environment."""

    perception: Detector = field(default_factory=GroundTruthDetector)
    navigation: NavigationConfig = field(default_factory=NavigationConfig)
    planner: Planner | str = "fast_downward"
    max_steps: int = 1000
    image_size: int = 64
    planner_timeout: float = 10.0
    merge_iou: float = 0.3
    merge_overlap: float | None = 0.5
    min_views: int = 1
    replan_every_step: bool = False
    search_unseen: bool = True  # VSP: the Planner looks in closed receptacles while the object is unseen

    def __post_init__(self) -> None:
        if isinstance(self.planner, str):
            self.planner = get_planner(self.planner)

    def episode_config(self) -> EpisodeConfig:
        return EpisodeConfig(max_steps=self.max_steps, image_size=self.image_size, rewards=RewardConfig(),
                             merge_iou=self.merge_iou, merge_overlap=self.merge_overlap, min_views=self.min_views,
                             planner_timeout=self.planner_timeout,
                             replan_every_step=self.replan_every_step, search_unseen=self.search_unseen)


@dataclass
class _LearnedAgent(_KitchenEpisodeAgent):
    checkpoint: str | None = None  # None: the checkpoint shipped for the task
    task: str | None = None  # "iqa", "vsp" or "eqa": load (and check) the checkpoint when built
    greedy: bool = False  # False: actions sampled from the policy, seeded by the episode (reproducible)
    kind = ""

    def __post_init__(self) -> None:
        super().__post_init__()
        self._policies: dict[str, Policy] = {}
        if self.task is not None:
            self.policy(self.task)

    def policy(self, task: str) -> Policy:
        if task not in self._policies:
            task_interface(task)  # an unknown task fails here, in one line
            path = self.checkpoint or shipped_checkpoint(self.kind, task)
            self._policies[task] = load_policy(path, task=task, kind=self.kind, greedy=self.greedy)
        return self._policies[task]

    def environment(self, sim: Simulator, policy: Policy) -> Any:
        raise NotImplementedError

    def run_episode(self, sim: Simulator, task: Any, episode: Any) -> EpisodeOutcome:
        started = time.perf_counter()
        policy = self.policy(task.name)
        policy.seed = episode.seed
        env = self.environment(sim, policy)
        return agent_outcome(env, run_episode(env, policy, episode), started)


@dataclass
class HiprlAgent(_LearnedAgent):
    """HIP-RL: the trained Meta-Controller choosing among the direct controllers."""

    max_hierarchical_steps: int = 40
    kind = "hiprl"

    def environment(self, sim: Simulator, policy: Policy) -> HierarchicalEnv:
        config = HierarchicalConfig(controllers=policy.actions, max_hierarchical_steps=self.max_hierarchical_steps,
                                    episode=self.episode_config())
        return HierarchicalEnv(lambda scene: sim, self.perception, self.navigation, self.planner, config,
                               task=policy.task)


@dataclass
class LearningOnlyAgent(_LearnedAgent):
    """Learning Only: the same network trained over primitive actions."""

    max_steps: int = 500
    kind = "learning_only"

    def environment(self, sim: Simulator, policy: Policy) -> LearningOnlyEnv:
        return LearningOnlyEnv(lambda scene: sim, self.perception, self.navigation, self.planner,
                               LearningOnlyConfig(episode=self.episode_config()), task=policy.task)


@dataclass
class ScriptedHierarchyAgent(_KitchenEpisodeAgent):
    """The hierarchy under a fixed Meta-Controller (Scanner, Planner, then Explorer-Scanner-Planner
    rounds until the Planner reaches its goal, then the Stopper with the rule-based Answerer's
    reading): what HIP-RL's direct controllers achieve with no learning, and the teacher of
    its imitation warm start."""

    rounds: int = 3
    controllers: tuple[str, ...] = DIRECT_CONTROLLERS
    max_hierarchical_steps: int = 40

    def __post_init__(self) -> None:
        if self.rounds < 0:
            raise ConfigError(f"controller.rounds={self.rounds}: the scripted sequence needs zero or more rounds")
        super().__post_init__()
        self.config = HierarchicalConfig(controllers=tuple(self.controllers),
                                         max_hierarchical_steps=self.max_hierarchical_steps,
                                         episode=self.episode_config())

    def run_episode(self, sim: Simulator, task: Any, episode: Any) -> EpisodeOutcome:
        started = time.perf_counter()
        env = HierarchicalEnv(lambda scene: sim, self.perception, self.navigation, self.planner, self.config,
                              task=task.name)
        return agent_outcome(env, run_episode(env, ScriptedMetaController(env, self.rounds), episode), started)


@dataclass
class LanguageOnlyAgent:
    """SSPL's baseline b: the accuracy the question's wording gives away: IQA's from the
    trained bag-of-words model, EQA's from the training houses' answers to the same question
    (hiprl.tasks.eqa.language_only_answer). On VSP it does nothing, so it never succeeds
    (every VSP task needs actions)."""

    checkpoint: str = str(DEFAULT_CHECKPOINT)
    _model: LanguageOnlyModel = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._model = LanguageOnlyModel.load(Path(self.checkpoint))

    def run_episode(self, sim: Simulator, task: Any, episode: Any) -> EpisodeOutcome:
        sim.reset(episode.seed)  # judged on the room as it starts: no action was taken
        question = getattr(episode, "question", None)
        if question is None:
            answer = None
        elif isinstance(episode, EQAEpisode):  # EQA's words: the training houses' commonest answer
            answer = eqa_language_only_answer(question)
        else:
            answer = self._model.answer(question)
        return EpisodeOutcome(answer, 0, "answered" if question is not None else "stopped")
