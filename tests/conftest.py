"""Fixtures shared by every test folder."""

from __future__ import annotations

from collections.abc import Callable

import pytest
from omegaconf import DictConfig

from hiprl.runner.app import compose_app_config


def _compose_app_config(*overrides: str, hydra_config: bool = False) -> DictConfig:
    return compose_app_config(overrides, return_hydra_config=hydra_config)


@pytest.fixture
def compose_app() -> Callable[..., DictConfig]:
    """The app's config for these command-line overrides, as `python -m hiprl` composes it, without a
    run; with `hydra_config=True`, Hydra's own node (`cfg.hydra`: launcher, sweeper, choices) too."""
    return _compose_app_config
