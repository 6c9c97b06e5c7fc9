"""Direct controllers (Navigator, Explorer, Scanner, Planner, Answerer) and the agents built from them."""

from hiprl.controllers.acting import Actor, BudgetExhausted, ControllerResult
from hiprl.controllers.agents import EpisodeOutcome, OracleAgent, PlannerOnlyAgent, RandomAgent, goal_of
from hiprl.controllers.answerer import answer
from hiprl.controllers.explorer import Explorer
from hiprl.controllers.navigator import NavigationConfig, NavigationResult, Navigator
from hiprl.controllers.observer import Observer
from hiprl.controllers.planner import PLANNER_STATUSES, PlannerController, PlannerResult
from hiprl.controllers.scanner import SCAN_HORIZONS, Scanner, scan_stops
from hiprl.controllers.search import astar, step_distances

__all__ = [
    "Actor", "BudgetExhausted", "ControllerResult", "EpisodeOutcome", "OracleAgent", "PlannerOnlyAgent",
    "RandomAgent", "goal_of", "answer", "Explorer", "NavigationConfig", "NavigationResult", "Navigator",
    "Observer", "PLANNER_STATUSES", "PlannerController", "PlannerResult", "SCAN_HORIZONS", "Scanner",
    "scan_stops", "astar", "step_distances",
]
