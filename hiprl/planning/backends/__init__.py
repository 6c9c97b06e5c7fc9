"""Planner backends behind one interface, found by name."""

from __future__ import annotations

from hiprl.planning.backends.base import Planner
from hiprl.planning.backends.enhsp import EnhspPlanner
from hiprl.planning.backends.fast_downward import FastDownwardPlanner

PLANNERS: dict[str, type[Planner]] = {
    FastDownwardPlanner.name: FastDownwardPlanner,
    EnhspPlanner.name: EnhspPlanner,
}


def get_planner(name: str, **options) -> Planner:
    """A planner backend by name, configured with its options (timeout, memory_limit_mb, search, ...)."""
    try:
        cls = PLANNERS[name]
    except KeyError:
        raise ValueError(f"unknown planner {name!r} (valid: {', '.join(PLANNERS)})") from None
    try:
        return cls(**options)
    except TypeError as error:
        raise ValueError(f"planner {name!r}: {error}") from None
