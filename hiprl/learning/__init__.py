"""The learned parts of HIP-RL: the Meta-Controller network, its environments, A3C training
(with an optional imitation warm start from the scripted Meta-Controller), checkpoints and
the evaluation policy (and the Language Only model)."""

from hiprl.artifacts import CheckpointError
from hiprl.learning.a3c import A3CConfig, TrainingResult, train
from hiprl.learning.checkpoint import load_checkpoint
from hiprl.learning.environment import EpisodeJudgement, LearningEnv, MetaObservation, RewardConfig
from hiprl.learning.imitation import ImitationConfig, ScriptedMetaController
from hiprl.learning.network import ANSWERS, MetaControllerNetwork, NetworkConfig
from hiprl.learning.policy import Decision, Policy, load_policy, run_episode
from hiprl.learning.vocabulary import Vocabulary, default_vocabulary

__all__ = [
    "ANSWERS",
    "A3CConfig",
    "CheckpointError",
    "Decision",
    "EpisodeJudgement",
    "ImitationConfig",
    "LearningEnv",
    "MetaControllerNetwork",
    "MetaObservation",
    "NetworkConfig",
    "Policy",
    "RewardConfig",
    "ScriptedMetaController",
    "TrainingResult",
    "Vocabulary",
    "default_vocabulary",
    "load_checkpoint",
    "load_policy",
    "run_episode",
    "train",
]
