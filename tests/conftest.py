"""Fixtures shared by every test folder."""

from __future__ import annotations

from collections.abc import Callable

import pytest
from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from omegaconf import DictConfig

from hiprl.config import register_configs
from hiprl.resources import CONF_DIR


def _compose_app_config(*overrides: str, hydra_config: bool = False) -> DictConfig:
    register_configs()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(config_name="config", overrides=list(overrides), return_hydra_config=hydra_config)
    finally:
        GlobalHydra.instance().clear()


@pytest.fixture
def compose_app() -> Callable[..., DictConfig]:
    """The app's config for these command-line overrides, as `python -m hiprl` composes it, without a
    run; with `hydra_config=True`, Hydra's own node (`cfg.hydra`: launcher, sweeper, choices) too."""
    return _compose_app_config
