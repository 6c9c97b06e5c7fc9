"""Agents: whole episodes from direct controllers sharing one knowledge state.

Every agent has `run_episode(sim, task, episode) -> EpisodeOutcome`: it
resets the simulator to the episode's seed, acts, and returns its answer (IQA)
and the number of primitive actions it took. Scoring is the task's business.

- PlannerOnlyAgent: the paper's "Planner Only" baseline, the Plan/Act/Observe/
  Replan loop without hierarchy; while the first plan is empty (nothing that
  matters is in view yet) it turns, running the detector at every stop.
- OracleAgent: "Planner With Global Information": GT detections, GT
  navigation, and every receptacle of the room known from the start; its
  path length is the episode's shortest-path estimate l_i for SPL. For VSP,
  when the object is not in view it first searches for it (the existence
  goal), since a plan can only move objects it knows of.
- RandomAgent: random navigation steps and a random answer, for smoke tests.
"""

from __future__ import annotations

import random
import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from hiprl.controllers.acting import Actor, BudgetExhausted
from hiprl.controllers.answerer import Answer, answer
from hiprl.controllers.navigator import NavigationConfig, Navigator
from hiprl.controllers.observer import Observer
from hiprl.controllers.planner import PlannerController, PlannerResult
from hiprl.controllers.scanner import SCAN_HORIZONS, scan_stops
from hiprl.knowledge import Box3D, DetectionsWriter, Goal, GridFrame, KnowledgeState, KnowledgeView
from hiprl.perception import DetectionFusion, Detector, GroundTruthDetector, depth_estimator_of
from hiprl.planning import DOMAIN_PATH, Planner, get_planner, load_domain
from hiprl.sim.interface import Simulator
from hiprl.sim.layout import ReceptacleSpec
from hiprl.tasks.eqa import ANSWERS as EQA_ANSWERS

DEFAULT_MAX_STEPS = 1000
GRID_MARGIN = 4  # cells of map beyond the reachable floor: the furniture and walls around it


@dataclass
class EpisodeOutcome:
    """What an agent did in one episode."""

    answer: Answer | None  # IQA: bool (existence, contains) or int (counting); EQA: a word; VSP: None
    length: int  # primitive actions taken, every one counted
    status: str  # why it stopped: goal_reached, impossible, budget_exhausted, planner_failed, ...
    trace: list[dict[str, Any]] = field(default_factory=list)  # what each controller did
    seconds: dict[str, float] = field(default_factory=dict)  # wall time by activity
    knowledge: KnowledgeView | None = field(default=None, repr=False, compare=False)  # what it knew at the end


def goal_of(episode: Any) -> Goal:
    """The knowledge state's goal for an IQA, VSP or EQA episode."""
    if hasattr(episode, "house"):  # EQA: about one piece of furniture of a house
        return Goal("eqa", episode.object, asks=episode.type, room=episode.room, relation=episode.relation)
    if hasattr(episode, "question"):
        if episode.type not in ("existence", "counting", "contains"):
            raise ValueError(f"unknown IQA question type {episode.type!r}")
        return Goal(f"iqa_{episode.type}", episode.object, episode.container)
    if hasattr(episode, "target"):
        return Goal("vsp", episode.object, episode.target)
    raise ValueError(f"not an IQA, VSP or EQA episode: {episode!r}")


def give_receptacles(writer: DetectionsWriter, receptacles: Iterable[ReceptacleSpec]) -> None:
    """A record of each of a layout's receptacles, with its true box, id and pose: what the planner
    with global information is given instead of detecting it."""
    for spec in receptacles:
        writer.add_receptacle(spec.iquad_type, Box3D.from_centre(spec.center, spec.size), 1.0,
                              spec.object_id, spec.openable, spec.opening_pose)


def _planner(planner: Planner | str) -> Planner:
    return get_planner(planner) if isinstance(planner, str) else planner


class EpisodeControllers:
    """The controllers of one episode, wired to one knowledge state."""

    def __init__(self, sim: Simulator, episode: Any, detector: Detector, navigation: NavigationConfig,
                 planner: Planner, domain_text: str, max_steps: int, planner_timeout: float,
                 merge_iou: float, replan_every_step: bool, receptacles_known: bool, prune_problem: bool = True,
                 merge_overlap: float | None = None, search_unseen: bool = True, min_views: int = 1):
        planner.reset()  # nothing an earlier episode planned may change this one's plans
        self.actor = Actor(sim, max_steps)
        self.actor.reset(episode.seed, getattr(episode, "start_pose", None))  # EQA's start is the episode's
        layout = sim.layout
        self.knowledge = KnowledgeState(GridFrame.around(layout.floor, margin=GRID_MARGIN))
        view = self.knowledge.view
        frame = view.space.frame
        self.goal = goal_of(episode)
        self.goal_writer = self.knowledge.claim_goal()
        self.goal_writer.set(self.goal)
        self.navigator = Navigator(view, self.knowledge.claim_space(), self.actor, navigation, sim.intrinsics,
                                   true_grid=None if navigation.mapped else frame.grid_of_cells(layout.floor),
                                   depth=depth_estimator_of(detector))
        fusion = DetectionFusion(view, self.knowledge.claim_detections(), merge_iou=merge_iou,
                                 merge_overlap=merge_overlap, min_views=min_views,
                                 interaction_poses={r.object_id: r.opening_pose for r in layout.receptacles})
        if receptacles_known:
            self.navigator.reveal()
            give_receptacles(fusion.writer, layout.receptacles)
        # EQA's Answerer names colours: its looks carry RGB, for the records' colour features.
        colour_modalities = ("rgb",) if self.goal.template == "eqa" else ()
        self.observer = Observer(self.actor, detector, fusion, self.navigator, extra_modalities=colour_modalities)
        self.planner = PlannerController(view, self.knowledge.claim_interaction(), self.actor, self.navigator,
                                         self.observer, planner, domain_text, timeout=planner_timeout,
                                         replan_every_step=replan_every_step, prune=prune_problem,
                                         search_unseen=search_unseen, vocabulary=sim.vocabulary)
        self.trace: list[dict[str, Any]] = []

    def plan(self) -> PlannerResult:
        result = self.planner.run()
        self.trace.append({"controller": "planner", "status": result.status, "steps": result.steps,
                           "plans": result.plans, "actions": list(result.actions),
                           "failures": list(result.failures), "destinations": [list(d) for d in result.destinations],
                           "message": result.message})
        return result

    def outcome(self, status: str, started: float) -> EpisodeOutcome:
        seconds = {k: round(v, 4) for k, v in self.actor.seconds.items()}
        seconds["total"] = round(time.perf_counter() - started, 4)
        return EpisodeOutcome(answer(self.knowledge.view, self.goal), self.actor.steps, status, self.trace,
                              seconds, self.knowledge.view)


@dataclass
class _PlanningAgent:
    planner: Planner | str = "fast_downward"
    max_steps: int = DEFAULT_MAX_STEPS
    planner_timeout: float = 10.0
    merge_iou: float = 0.3
    merge_overlap: float | None = 0.5  # without ids, also merge when this share of the smaller box overlaps
    min_views: int = 1  # without ids, a detection becomes a record once this many views have seen it
    replan_every_step: bool = False
    prune_problem: bool = True  # give the planner only what the goal can depend on
    search_unseen: bool = True  # VSP: plan to look in closed receptacles while the object is unseen

    def __post_init__(self):
        if self.max_steps < 1:
            raise ValueError(f"max_steps must be positive, got {self.max_steps}")
        if self.planner_timeout <= 0:
            raise ValueError(f"planner_timeout must be positive, got {self.planner_timeout}")
        if not 0.0 <= self.merge_iou < 1.0:
            raise ValueError(f"merge_iou must be in [0, 1), got {self.merge_iou}")
        if self.merge_overlap is not None and not 0.0 < self.merge_overlap <= 1.0:
            raise ValueError(f"merge_overlap must be in (0, 1] or null, got {self.merge_overlap}")
        if self.min_views < 1:
            raise ValueError(f"min_views must be at least 1, got {self.min_views}")
        self.planner = _planner(self.planner)
        self._domain_text = load_domain(DOMAIN_PATH)

    def _episode(self, sim, episode, detector, navigation, receptacles_known) -> EpisodeControllers:
        return EpisodeControllers(sim, episode, detector, navigation, self.planner, self._domain_text, self.max_steps,
                        self.planner_timeout, self.merge_iou, self.replan_every_step, receptacles_known,
                        self.prune_problem, self.merge_overlap, self.search_unseen, self.min_views)


@dataclass
class PlannerOnlyAgent(_PlanningAgent):
    """Planner Only: plan, act, observe, replan; no hierarchy."""

    perception: Detector = field(default_factory=GroundTruthDetector)
    navigation: NavigationConfig = field(default_factory=NavigationConfig)

    def run_episode(self, sim: Simulator, task: Any, episode: Any) -> EpisodeOutcome:
        started = time.perf_counter()
        run = self._episode(sim, episode, self.perception, self.navigation, receptacles_known=False)
        run.observer.look()
        result = run.plan()
        # The paper's rule: while the plan is empty at the start, turn (and look up and down).
        if not result.actions and result.status in ("goal_reached", "impossible"):
            here = run.actor.pose.horizon
            stops = scan_stops(run.actor, (here,) + tuple(h for h in SCAN_HORIZONS if h != here))
            next(stops)  # the first stop is where the agent already looked
            try:
                for _ in stops:
                    run.observer.look()
                    result = run.plan()
                    if result.actions or result.status not in ("goal_reached", "impossible"):
                        break
            except BudgetExhausted:
                return run.outcome("budget_exhausted", started)
        return run.outcome(result.status, started)


@dataclass
class OracleAgent(_PlanningAgent):
    """Planner With Global Information: GT detections and navigation, all receptacles known."""

    # Its search for a hidden VSP object is a whole tour (an existence goal), planned at once:
    # the shortest-path estimate l_i, which the greedy one-receptacle-at-a-time search is not.
    search_unseen: bool = False

    def run_episode(self, sim: Simulator, task: Any, episode: Any) -> EpisodeOutcome:
        started = time.perf_counter()
        run = self._episode(sim, episode, GroundTruthDetector(), NavigationConfig(mode="gt"),
                            receptacles_known=True)
        run.observer.look()
        result = run.plan()
        if result.status == "impossible" and run.goal.template == "vsp":
            # The object is hidden: search for it as an existence question would, then do the task.
            run.goal_writer.set(Goal("iqa_existence", run.goal.object_class))
            result = run.plan()
            run.goal_writer.set(run.goal)
            if result.status == "goal_reached":
                result = run.plan()
        return run.outcome(result.status, started)


@dataclass
class RandomAgent:
    """Random navigation steps, then a random answer: a floor for smoke tests."""

    steps: int = 20
    seed: int = 0

    def run_episode(self, sim: Simulator, task: Any, episode: Any) -> EpisodeOutcome:
        started = time.perf_counter()
        rng = random.Random(f"{self.seed}:{episode.scene}:{episode.seed}")
        actor = Actor(sim, self.steps)
        actor.reset(episode.seed)
        for _ in range(self.steps):
            actor.step(rng.choice(("MoveAhead", "MoveAhead", "RotateLeft", "RotateRight")))
        goal = goal_of(episode)
        guess: Answer | None = None
        if goal.template == "iqa_counting":
            guess = rng.randint(0, 3)
        elif goal.template.startswith("iqa_"):
            guess = rng.random() < 0.5
        elif goal.template == "eqa":
            guess = rng.choice(EQA_ANSWERS[goal.asks])
        seconds = {"total": round(time.perf_counter() - started, 4)}
        return EpisodeOutcome(guess, actor.steps, "done", [], seconds)
