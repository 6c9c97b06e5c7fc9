"""Config targets that are not components themselves."""

from __future__ import annotations

from hiprl.errors import ComponentUnavailable


def unavailable(component: str, reason: str) -> None:
    """Target of a config option that the interface names but cannot build yet.

    `hiprl.runner.validate` reports it before any work starts; building it
    directly fails the same way.
    """
    raise ComponentUnavailable(f"{component} is not available yet: {reason}")
