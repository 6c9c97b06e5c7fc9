"""Direct controllers (Navigator, Explorer, Scanner, Planner, Answerer) and the agents built from them."""

from hiprl.controllers.acting import Actor, BudgetExhausted, ControllerResult
from hiprl.controllers.agents import (
    EpisodeControllers,
    EpisodeOutcome,
    OracleAgent,
    PlannerOnlyAgent,
    RandomAgent,
    goal_of,
)
from hiprl.controllers.answerer import answer
from hiprl.controllers.explorer import Explorer
from hiprl.controllers.navigator import NavigationConfig, NavigationResult, Navigator
from hiprl.controllers.observer import Observer
from hiprl.controllers.planner import PLANNER_STATUSES, PlannerController, PlannerResult
from hiprl.controllers.scanner import SCAN_HORIZONS, Scanner, scan_stops
from hiprl.controllers.search import astar, step_distances

__all__ = [
    "PLANNER_STATUSES",
    "SCAN_HORIZONS",
    "Actor",
    "BudgetExhausted",
    "ControllerResult",
    "EpisodeControllers",
    "EpisodeOutcome",
    "Explorer",
    "NavigationConfig",
    "NavigationResult",
    "Navigator",
    "Observer",
    "OracleAgent",
    "PlannerController",
    "PlannerOnlyAgent",
    "PlannerResult",
    "RandomAgent",
    "Scanner",
    "answer",
    "astar",
    "goal_of",
    "scan_stops",
    "step_distances",
]
