"""The symbolic half of HIP-RL: PDDL domain, goal templates, problem writer, planner backends.

    from hiprl.planning import build_problem, get_planner, load_domain, solve
    problem = build_problem(state, "iqa_existence", object_type="Mug")   # state: a PlanningState
    result = solve(load_domain(), problem.text, planner="fast_downward", timeout=10)
    if result.plan:
        first = problem.resolve(result.plan[0])   # GotoLocation(agent="agent0", start=..., end=...)

`solve` keeps one warm backend per planner name and options between calls. A
controller that replans should keep its own planner (`get_planner(name,
**options)`, or the Hydra `planner` group) and call its `.solve(domain_text,
problem_text)` again and again: the Fast Downward backend then reuses its
translation and, when the state is the one the last plan predicted, the rest of
that plan (benchmarks/planning/README.md); `.reset()` forgets both, so that
what one episode planned cannot change the next.

Neither raises for a planner failure: the result's status says what happened
(solved, goal_already_true, unsolvable, timeout, error with the planner's message).
"""

from __future__ import annotations

from hiprl.planning.backends import PLANNERS, get_planner
from hiprl.planning.backends.base import Planner
from hiprl.planning.backends.enhsp import EnhspPlanner
from hiprl.planning.backends.fast_downward import FastDownwardPlanner
from hiprl.planning.goals import GoalTemplate, available_goals, load_goal, type_constant
from hiprl.planning.pddl import DOMAIN_PATH, load_domain, load_problem, normalise_domain, normalise_problem
from hiprl.planning.problem import (
    NameMap,
    ObjectState,
    PlanningProblem,
    PlanningState,
    ReceptacleState,
    build_problem,
    write_problem,
)
from hiprl.planning.result import (
    CloseObject,
    GotoLocation,
    OpenObject,
    PickupObject,
    PlanAction,
    PlanResult,
    PlanStatus,
    PutObject,
    parse_action,
)
from hiprl.planning.sexpr import PddlError

DEFAULT_TIMEOUT = 30.0


def solve(
    domain_text: str,
    problem_text: str,
    planner: str = "fast_downward",
    timeout: float = DEFAULT_TIMEOUT,
    **options,
) -> PlanResult:
    """Solve with a backend by name; an unknown name or option raises ValueError, nothing else does.

    Backends are kept warm between calls with the same name and options (their translator
    process, translations and plans), so that a script solving problem after problem pays
    start-up and grounding once per kind of problem, not per call."""
    key = f"{planner}:{sorted(options.items())!r}"
    backend = _WARM_BACKENDS.pop(key, None) or get_planner(planner, **options)
    _WARM_BACKENDS[key] = backend  # most recently used last
    while len(_WARM_BACKENDS) > _MAX_WARM_BACKENDS:
        _WARM_BACKENDS.pop(next(iter(_WARM_BACKENDS))).close()
    return backend.solve(domain_text, problem_text, timeout=timeout)


_WARM_BACKENDS: dict[str, Planner] = {}
_MAX_WARM_BACKENDS = 4


__all__ = [
    "DOMAIN_PATH",
    "PLANNERS",
    "CloseObject",
    "EnhspPlanner",
    "FastDownwardPlanner",
    "GoalTemplate",
    "GotoLocation",
    "NameMap",
    "ObjectState",
    "OpenObject",
    "PddlError",
    "PickupObject",
    "PlanAction",
    "PlanResult",
    "PlanStatus",
    "Planner",
    "PlanningProblem",
    "PlanningState",
    "PutObject",
    "ReceptacleState",
    "available_goals",
    "build_problem",
    "get_planner",
    "load_domain",
    "load_goal",
    "load_problem",
    "normalise_domain",
    "normalise_problem",
    "parse_action",
    "solve",
    "type_constant",
    "write_problem",
]
