"""`mode=train`: A3C training of HIP-RL's Meta-Controller or of Learning Only, from config.

Hyperparameters live in `conf/learning/<name>.yaml` (`hiprl.yaml`,
`learning_only.yaml`, ...), one section per dataclass: `a3c` (A3CConfig),
`network` (NetworkConfig's sizes), `environment` (HierarchicalConfig or
LearningOnlyConfig), `imitation` (ImitationConfig: HIP-RL's optional warm
start by cloning the scripted controller sequence) and `episodes` (training
episodes in the pool). Any key can be overridden from the command line
through the mode's `a3c`, `network`, `environment` and `imitation` mappings.
"""

from __future__ import annotations

import dataclasses
import functools
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import torch
from omegaconf import OmegaConf

from hiprl.artifacts import ExperimentLogger, save_checkpoint
from hiprl.config import from_mapping
from hiprl.controllers.navigator import NavigationConfig
from hiprl.errors import ConfigError
from hiprl.learning.a3c import A3CConfig, TrainingResult, load_compatible_checkpoint, train
from hiprl.learning.checkpoint import CHECKPOINT_NAME, FORMAT
from hiprl.learning.hierarchical_env import HierarchicalConfig, HierarchicalEnv
from hiprl.learning.imitation import ImitationConfig, warm_start
from hiprl.learning.kitchen_env import KitchenFactory
from hiprl.learning.learning_only import LearningOnlyConfig, LearningOnlyEnv
from hiprl.learning.network import MetaControllerNetwork, NetworkConfig
from hiprl.learning.task_interface import task_interface
from hiprl.learning.vocabulary import task_vocabulary
from hiprl.perception import Detector
from hiprl.planning import Planner
from hiprl.resources import CONF_DIR
from hiprl.sim.interface import Simulator

LEARNING_CONF_DIR = CONF_DIR / "learning"
IMITATION_SUMMARY = "imitation.json"  # a warm-started run's demonstrations and cloning losses
IMITATION_CHECKPOINT = "imitation.pt"  # its cloned policy, before any A3C update
KINDS: dict[str, tuple[type, type]] = {  # controller -> (environment config, environment)
    "hiprl": (HierarchicalConfig, HierarchicalEnv),
    "learning_only": (LearningOnlyConfig, LearningOnlyEnv),
}
SECTIONS = ("a3c", "network", "environment", "imitation", "episodes")
_NETWORK_DERIVED = ("actions", "vocabulary_size", "map_channels", "answer_head", "feature_dim", "image_size",
                    "answers", "image_channels", "reading_skip")


@dataclass(frozen=True)
class TrainingSettings:
    kind: str  # "hiprl" or "learning_only"
    a3c: A3CConfig
    network: dict[str, Any]  # NetworkConfig's sizes (what the environment does not fix)
    environment: HierarchicalConfig | LearningOnlyConfig
    episodes: int = 2000  # training episodes the workers cycle through
    imitation: ImitationConfig = dataclasses.field(default_factory=ImitationConfig)  # off unless imitation.episodes > 0 (HIP-RL only)

    @classmethod
    def load(cls, kind: str, name: str | None = None, overrides: Mapping[str, Any] | None = None) -> TrainingSettings:
        """conf/learning/<name or kind>.yaml with `overrides` merged over it."""
        if kind not in KINDS:
            raise ConfigError(f"mode=train trains controller=hiprl or controller=learning_only, not {kind}")
        path = LEARNING_CONF_DIR / f"{name or kind}.yaml"
        if not path.is_file():
            available = ", ".join(sorted(p.stem for p in LEARNING_CONF_DIR.glob("*.yaml")))
            raise ConfigError(f"no training settings {path.name} in {LEARNING_CONF_DIR} (available: {available})")
        merged = OmegaConf.merge(OmegaConf.load(path), OmegaConf.create(dict(overrides or {})))
        values = OmegaConf.to_container(merged, resolve=True)
        unknown = sorted(set(values) - set(SECTIONS))
        if unknown:
            raise ConfigError(f"{path.name}: unknown section {unknown[0]!r} (sections: {', '.join(SECTIONS)})")
        network = dict(values.get("network") or {})
        sizes = {f.name for f in dataclasses.fields(NetworkConfig)} - set(_NETWORK_DERIVED)
        bad = sorted(set(network) - sizes)
        if bad:
            raise ConfigError(f"network.{bad[0]}: unknown or derived key (network sizes: {', '.join(sorted(sizes))})")
        imitation = from_mapping(ImitationConfig, values.get("imitation") or {}, "imitation")
        if imitation.episodes > 0 and kind != "hiprl":
            raise ConfigError(f"imitation.episodes={imitation.episodes}: the imitation warm start is for HIP-RL's "
                              f"Meta-Controller, not {kind}")
        return cls(
            kind=kind,
            a3c=from_mapping(A3CConfig, values.get("a3c") or {}, "a3c"),
            network={k: tuple(v) if isinstance(v, list) else v for k, v in network.items()},
            environment=from_mapping(KINDS[kind][0], values.get("environment") or {}, "environment"),
            episodes=int(values.get("episodes", 2000)),
            imitation=imitation,
        )

    def network_config(self, task: str) -> NetworkConfig:
        env, interface = self.environment, task_interface(task)
        actions = env.controllers if isinstance(env, HierarchicalConfig) else LearningOnlyEnv.actions
        return NetworkConfig(actions=tuple(actions), vocabulary_size=len(task_vocabulary(task)),
                             map_channels=interface.map_channels, answer_head=interface.answer_head,
                             feature_dim=env.feature_dim(len(interface.answers)), image_size=env.episode.image_size,
                             answers=interface.answers, image_channels=interface.image_channels,
                             reading_skip=interface.reading_skip, **self.network)


def _training_episodes(task: Any, count: int, seed: int) -> list:
    return list(task.episodes("train", count=count, seed=seed))


def train_controller(settings: TrainingSettings, task: Any, make_simulator: Callable[[str], Simulator],
                     perception: Detector, navigation: NavigationConfig, planner: Planner, run_dir: str | Path,
                     logger: ExperimentLogger | None = None, resume_from: str | Path | None = None,
                     init_from: str | Path | None = None) -> TrainingResult:
    """Train `settings.kind` for `task` (the runner's IQATask or VSPTask) into `run_dir`.

    `make_simulator(scene)` builds a room's simulator; it, the task, the detector,
    the navigation config and the planner must pickle (workers are processes).
    A fresh run starts from `init_from`'s network when given (fine-tuning a trained
    controller, e.g. under learned perception): a new optimizer, its own step count and
    curves, any number of workers. A run that resumes ignores it.
    """
    environment_type = KINDS[settings.kind][1]
    factory = KitchenFactory(
        make_env_around=functools.partial(environment_type, detector=perception, navigation=navigation,
                                          planner=planner, config=settings.environment, task=task.name),
        make_simulator=make_simulator,
        episodes=functools.partial(_training_episodes, task),
        workers=settings.a3c.workers,
        episode_count=settings.episodes,
        seed=settings.a3c.seed,
    )
    metadata = {"settings": json.loads(json.dumps(dataclasses.asdict(settings), default=str)),
                "navigation": navigation.mode, "perception": type(perception).__name__}
    network_config = settings.network_config(task.name)
    vocabulary = task_vocabulary(task.name)
    run_dir = Path(run_dir)
    fresh = resume_from is None and not (run_dir / CHECKPOINT_NAME).is_file()
    initial_weights = None
    if init_from is not None and settings.imitation.episodes > 0:
        raise ConfigError(f"init_from={init_from} and imitation.episodes={settings.imitation.episodes} both "
                          f"initialise the network: choose one")
    if fresh and init_from is not None:
        initial_weights = load_compatible_checkpoint(init_from, task.name, settings.kind, network_config,
                                                     vocabulary)["model"]
        metadata["init_from"] = str(init_from)
    if fresh and settings.imitation.episodes > 0:
        torch.manual_seed(settings.a3c.seed)
        network = MetaControllerNetwork(network_config)
        summary = warm_start(network, vocabulary, factory, settings.imitation, settings.a3c.discount,
                             settings.a3c.workers, settings.a3c.seed, progress=settings.a3c.progress)
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / IMITATION_SUMMARY).write_text(json.dumps(summary, indent=2) + "\n")
        metadata["imitation"] = {key: value for key, value in summary.items() if key != "epochs"}
        initial_weights = network.state_dict()
        # The cloned policy alone, evaluable like any checkpoint (controller.checkpoint=...).
        save_checkpoint(run_dir / IMITATION_CHECKPOINT, {
            "task": task.name, "kind": settings.kind, "network": network_config.to_dict(),
            "vocabulary": list(vocabulary.words), "model": initial_weights, "metadata": metadata,
        }, FORMAT)
    return train(network_config, vocabulary, settings.a3c, factory, run_dir,
                 task=task.name, kind=settings.kind, resume_from=resume_from, logger=logger, metadata=metadata,
                 initial_weights=initial_weights)
