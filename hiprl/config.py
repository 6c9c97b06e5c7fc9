"""The typed schema of hiprl's Hydra config.

The top level is a structured config registered with Hydra's ConfigStore as
`hiprl_schema` (conf/config.yaml puts it first in its defaults list), so a
mistyped top-level key or a value of the wrong type fails while composing.
Component groups (task, simulator, perception, navigation, planner,
controller, logger) hold `_target_` nodes whose keys vary by option; their
schema is the target's own signature, checked by `hiprl.runner.validate`
before any work starts.
"""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING

from hiprl.errors import ConfigError


class Split(str, Enum):
    """IQUAD's splits: training rooms, held-out seeds in training rooms, unseen rooms."""

    train = "train"
    seen = "seen"
    unseen = "unseen"


class Backend(str, Enum):
    """Where evaluation episodes (`eval.backend`) and A3C workers (`mode.a3c.backend`) run:
    local processes, or Ray actors on a local Ray instance or a cluster."""

    local = "local"
    ray = "ray"


@dataclass
class EvalConfig:
    episodes: int = 20
    workers: int = 1  # processes (or Ray actors) that run episodes in parallel
    progress: bool = True  # show a progress bar
    backend: Backend = Backend.local  # local processes, or ray (pip install 'hiprl[ray]')
    # The Ray cluster eval.backend=ray runs on: null is Ray's default (RAY_ADDRESS, else the
    # cluster `ray start` last started on this machine, else a new local instance), or an
    # address such as auto, HOST:6379 or ray://HOST:10001.
    ray_address: Optional[str] = None  # noqa: UP045
    # Controllers every episode is also run with: the reference's path length is
    # the episode's shortest-path estimate l_i (SPL), the baseline's accuracy is
    # SSPL's b. Chosen in conf/config.yaml's defaults list.
    reference: Any = MISSING
    baseline: Any = MISSING
    # An earlier evaluation (its output directory or episodes.jsonl) of the same
    # episodes with the same reference, baseline, simulator, navigation and planner:
    # its l_i and baseline successes are reused instead of running those controllers again.
    reference_from: Optional[str] = None  # noqa: UP045 (OmegaConf reads Optional, not X | None)


@dataclass
class HiprlConfig:
    task: Any = MISSING
    simulator: Any = MISSING
    perception: Any = MISSING
    navigation: Any = MISSING
    planner: Any = MISSING
    controller: Any = MISSING
    mode: Any = MISSING
    logger: Any = MISSING
    seed: int = 0
    split: Split = Split.unseen
    eval: EvalConfig = field(default_factory=EvalConfig)


def register_configs() -> None:
    ConfigStore.instance().store(name="hiprl_schema", node=HiprlConfig)


def from_mapping(cls: type, values: Mapping[str, Any], where: str) -> Any:
    """A (nested, frozen) dataclass from a mapping; unknown keys are a one-line ConfigError."""
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - names)
    if unknown:
        raise ConfigError(f"{where}.{unknown[0]}: unknown key (valid keys: {', '.join(sorted(names))})")
    converted = {}
    for name, value in values.items():
        if dataclasses.is_dataclass(hints[name]) and isinstance(value, Mapping):
            value = from_mapping(hints[name], value, f"{where}.{name}")
        elif isinstance(value, list):
            value = tuple(value)
        converted[name] = value
    try:
        return cls(**converted)
    except TypeError as error:
        raise ConfigError(f"{where}: {error}") from None
