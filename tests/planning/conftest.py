"""Shared helpers for the planning tests: the domain, and unified-planning as an independent checker."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from hiprl.planning import DOMAIN_PATH, load_domain, normalise_problem


@pytest.fixture(scope="session")
def domain_text() -> str:
    return load_domain(DOMAIN_PATH)


def up_problem(domain: str, problem: str, tmp_path: Path):
    """The task as unified-planning reads it (its own PDDL parser, not ours)."""
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import get_environment

    get_environment().credits_stream = None
    tmp_path.mkdir(parents=True, exist_ok=True)
    (tmp_path / "domain.pddl").write_text(domain)
    (tmp_path / "problem.pddl").write_text(normalise_problem(problem))
    reader = PDDLReader()
    return reader, reader.parse_problem(str(tmp_path / "domain.pddl"), str(tmp_path / "problem.pddl"))


def validate(domain: str, problem: str, actions: tuple[str, ...], tmp_path: Path) -> float:
    """The plan's cost according to unified-planning's PlanValidator; fails the test if it is not VALID."""
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.shortcuts import PlanValidator

    reader, task = up_problem(domain, problem, tmp_path)
    plan = reader.parse_plan_string(task, "\n".join(actions))
    # The paper's `distance` function is untyped, so unified-planning sees it undefined between
    # non-locations and refuses the task's kind; the validator itself handles every construct used.
    with PlanValidator(name="sequential_plan_validator") as validator:
        validator.skip_checks = True
        result = validator.validate(task, plan)
    assert result.status is ValidationResultStatus.VALID, result.reason
    (cost,) = result.metric_evaluations.values()
    return float(cost)


def goal_holds(domain: str, problem: str, tmp_path: Path) -> bool:
    """Whether the problem's goal holds in its initial state, by unified-planning's simulator."""
    from unified_planning.shortcuts import SequentialSimulator

    _, task = up_problem(domain, problem, tmp_path)
    with warnings.catch_warnings():  # it warns that it cannot tell whether it supports the kind: it does
        warnings.simplefilter("ignore", UserWarning)
        with SequentialSimulator(task, name="sequential_simulator") as simulator:
            simulator.skip_checks = True
            return simulator.is_goal(simulator.get_initial_state())


def pytest_configure(config):
    # unified-planning's PDDL reader calls a pyparsing API that pyparsing now marks deprecated.
    config.addinivalue_line("filterwarnings", "ignore:'parseString' deprecated")
