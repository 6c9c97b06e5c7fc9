"""The Meta-Controller network (the paper's network figure).

Two branches, both conditioned on the question (IQA, EQA) or task (VSP) embedding:
- object map: the embedding tiled over the top-down detected-object map,
  several convolutions, then a spatial *sum* (no attention, so counts survive);
- image: small CNN features of the current image (RGB, and for EQA a mask of
  the question's subject in view) with the embedding tiled
  over them, a question-conditioned spatial attention, then a GRU for
  temporal context (the object map is additive and needs none).
Both feed one fully connected layer (with the question embedding and the
controllers' report: last controller and status, the rule-based Answerer's
reading of the map, budget used) with heads for the policy (over the
configured actions: direct controllers, or primitive actions for Learning
Only), the value and, for IQA and EQA, the answer (over the task's answers:
hiprl.learning.task_interface).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import NamedTuple

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from hiprl.errors import ConfigError
from hiprl.learning.environment import LearningEnv, MetaObservation
from hiprl.learning.task_interface import IQA_ANSWERS
from hiprl.learning.vocabulary import Vocabulary

#: The answer head's classes for IQA: yes/no questions and counts 0..3 (EQA's: its task interface).
ANSWERS: tuple[str, ...] = IQA_ANSWERS


@dataclass(frozen=True)
class NetworkConfig:
    actions: tuple[str, ...]  # what the policy head chooses between
    vocabulary_size: int
    map_channels: int  # channels of the detected-object map
    answer_head: bool  # IQA, EQA: True; VSP: False
    feature_dim: int = 0  # length of the observation's feature vector, fed to the FC layer
    image_size: int = 64  # the image is image_size x image_size
    answers: tuple[str, ...] = ANSWERS  # the answer head's classes (the task's)
    image_channels: int = 3  # RGB, plus EQA's subject mask
    reading_skip: bool = False  # add the Answerer's reading to the answer logits, times a learned gain
    reading_gain: float = 4.0  # that gain's starting value: the reading's answer starts far ahead
    word_dim: int = 32
    text_dim: int = 64  # question/task embedding (GRU over words)
    map_conv_channels: tuple[int, ...] = (32, 32, 64)
    image_conv_channels: tuple[int, ...] = (16, 32, 32)
    attention_dim: int = 32
    image_gru_dim: int = 64
    hidden_dim: int = 128
    map_sum_scale: float = 0.02  # the map's spatial sum is scaled by this: it grows with the room's area

    def __post_init__(self) -> None:
        if len(self.actions) < 2:
            raise ConfigError(f"the policy needs at least two actions to choose between, got {list(self.actions)}")
        if len(set(self.actions)) != len(self.actions):
            raise ConfigError(f"actions repeat: {list(self.actions)}")
        if self.image_size < 16:
            raise ConfigError(f"image_size must be at least 16 pixels, got {self.image_size}")

    def mismatch(self, env: LearningEnv) -> str | None:
        """What an environment offers differently from what this network reads, or None."""
        offered = (tuple(env.actions), env.map_channels, env.feature_dim, env.image_channels)
        expected = (self.actions, self.map_channels, self.feature_dim, self.image_channels)
        if offered == expected:
            return None
        return (f"actions {list(offered[0])}, {offered[1]} map channels, {offered[2]} features and {offered[3]} "
                f"image channels, where the network has actions {list(expected[0])}, {expected[1]} map channels, "
                f"{expected[2]} features and {expected[3]} image channels")

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, values: dict) -> NetworkConfig:
        tuples = {k: tuple(v) for k, v in values.items() if isinstance(v, list)}
        return cls(**{**values, **tuples})


class Inputs(NamedTuple):
    """One batch of network inputs (B states)."""

    object_map: torch.Tensor  # (B, C, H, W) float
    tokens: torch.Tensor  # (B, L) int64, padded with 0
    token_counts: torch.Tensor  # (B,) int64, >= 1
    image: torch.Tensor  # (B, image_channels, S, S) float in [0, 1]
    features: torch.Tensor  # (B, F) float
    answer_reading: torch.Tensor | None = None  # (B, len(answers)) float: the Answerer's one-hot


class Outputs(NamedTuple):
    policy_logits: torch.Tensor  # (B, len(actions))
    value: torch.Tensor  # (B,)
    answer_logits: torch.Tensor | None  # (B, len(answers)) or None without an answer head
    hidden: torch.Tensor  # (B, image_gru_dim): the image GRU's state for the next step


def observation_inputs(observation: MetaObservation, vocabulary: Vocabulary, device: str = "cpu") -> Inputs:
    """A batch of one from an environment's observation."""
    tokens = torch.tensor([vocabulary.encode(observation.text)], dtype=torch.int64)
    image = torch.as_tensor(np.ascontiguousarray(observation.image)).permute(2, 0, 1).unsqueeze(0)
    return Inputs(
        object_map=torch.as_tensor(np.asarray(observation.object_map, dtype=np.float32)).unsqueeze(0).to(device),
        tokens=tokens.to(device),
        token_counts=torch.tensor([tokens.shape[1]], dtype=torch.int64),
        image=(image.float() / 255.0).to(device),
        features=torch.as_tensor(np.asarray(observation.features, dtype=np.float32)).unsqueeze(0).to(device),
        answer_reading=None if observation.answer_reading is None else
        torch.as_tensor(np.asarray(observation.answer_reading, dtype=np.float32)).unsqueeze(0).to(device),
    )


def _conv_stack(in_channels: int, channels: tuple[int, ...], kernel: int, stride: int) -> nn.Sequential:
    layers: list[nn.Module] = []
    for out_channels in channels:
        layers += [nn.Conv2d(in_channels, out_channels, kernel, stride=stride, padding=kernel // 2), nn.ELU()]
        in_channels = out_channels
    return nn.Sequential(*layers)


def _tile(vector: torch.Tensor, like: torch.Tensor) -> torch.Tensor:
    return vector[:, :, None, None].expand(-1, -1, like.shape[2], like.shape[3])


class MetaControllerNetwork(nn.Module):
    def __init__(self, config: NetworkConfig) -> None:
        super().__init__()
        self.config = config
        c = config
        self.word_embedding = nn.Embedding(c.vocabulary_size, c.word_dim, padding_idx=0)
        self.text_gru = nn.GRU(c.word_dim, c.text_dim, batch_first=True)

        self.map_convs = _conv_stack(c.map_channels + c.text_dim, c.map_conv_channels, kernel=3, stride=1)

        self.image_convs = _conv_stack(c.image_channels, c.image_conv_channels, kernel=3, stride=2)
        image_features = c.image_conv_channels[-1]
        self.attention = nn.Sequential(
            nn.Conv2d(image_features + c.text_dim, c.attention_dim, 1), nn.ELU(), nn.Conv2d(c.attention_dim, 1, 1)
        )
        self.image_gru = nn.GRUCell(image_features + c.text_dim, c.image_gru_dim)

        self.fc = nn.Linear(c.map_conv_channels[-1] + c.image_gru_dim + c.text_dim + c.feature_dim, c.hidden_dim)
        self.policy_head = nn.Linear(c.hidden_dim, len(c.actions))
        self.value_head = nn.Linear(c.hidden_dim, 1)
        self.answer_head = nn.Linear(c.hidden_dim, len(c.answers)) if c.answer_head else None
        if c.answer_head and c.reading_skip:
            self.reading_gain = nn.Parameter(torch.tensor(float(c.reading_gain)))

    def initial_hidden(self, batch: int = 1) -> torch.Tensor:
        return torch.zeros(batch, self.config.image_gru_dim)

    def embed_text(self, tokens: torch.Tensor, token_counts: torch.Tensor) -> torch.Tensor:
        packed = nn.utils.rnn.pack_padded_sequence(
            self.word_embedding(tokens), token_counts.cpu(), batch_first=True, enforce_sorted=False
        )
        _, last = self.text_gru(packed)
        return last[0]

    def forward(self, inputs: Inputs, hidden: torch.Tensor) -> Outputs:
        text = self.embed_text(inputs.tokens, inputs.token_counts)

        object_map = inputs.object_map
        map_features = self.map_convs(torch.cat([object_map, _tile(text, object_map)], dim=1))
        map_vector = map_features.sum(dim=(2, 3)) * self.config.map_sum_scale

        image_features = self.image_convs(inputs.image)
        conditioned = torch.cat([image_features, _tile(text, image_features)], dim=1)
        weights = F.softmax(self.attention(conditioned).flatten(1), dim=1)  # (B, S*S)
        attended = (conditioned.flatten(2) * weights[:, None, :]).sum(dim=2)
        hidden = self.image_gru(attended, hidden)

        features = F.elu(self.fc(torch.cat([map_vector, hidden, text, inputs.features], dim=1)))
        answer_logits = self.answer_head(features) if self.answer_head is not None else None
        if answer_logits is not None and self.config.reading_skip:
            if inputs.answer_reading is None:
                raise ValueError("this network adds the Answerer's reading to its answers: the observation has none")
            answer_logits = answer_logits + self.reading_gain * inputs.answer_reading
        return Outputs(
            policy_logits=self.policy_head(features),
            value=self.value_head(features).squeeze(1),
            answer_logits=answer_logits,
            hidden=hidden,
        )


def answer_loss(answer_logits: torch.Tensor, true_answer: int) -> torch.Tensor:
    """Cross entropy of the answer head on one state: the last state of an episode,
    the only state the Stopper/Answerer is trained on."""
    return F.cross_entropy(answer_logits, torch.tensor([true_answer], device=answer_logits.device))
