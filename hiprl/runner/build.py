"""Building components from config nodes."""

from __future__ import annotations

from typing import Any

from hydra.errors import InstantiationException
from hydra.utils import instantiate

from hiprl.errors import ConfigError, HiprlError


def build(node: Any, **runtime_kwargs: Any) -> Any:
    """`hydra.utils.instantiate`, with a component's own HiprlError surfacing as itself.

    Hydra wraps whatever a target raises; a component that rejects its
    arguments with a one-line HiprlError should reach the user as that line.
    """
    try:
        return instantiate(node, **runtime_kwargs)
    except InstantiationException as error:
        cause = error.__cause__
        if isinstance(cause, HiprlError):
            raise cause from None
        if isinstance(cause, ValueError):
            raise ConfigError(f"{node.get('_target_', '?')}: {cause}") from None
        raise
