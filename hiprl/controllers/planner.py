"""The Planner controller: knowledge -> PDDL problem -> plan -> act -> detect -> replan.

Locations are the agent's pose and the interaction poses of the known
receptacles (receptacles sharing a pose share a location); distances are
primitive-step path lengths on the current free-space map. The first plan
action is executed (GotoLocation through the Navigator, the others as
simulator interactions), the detector runs where the paper runs it (when
navigation ends, unless the plan opens a door there next: the view with it
open, from the same pose, follows; and after opening), the interaction
section is updated to mirror the domain's effects, and the planner is asked
again.

With `prune` on, the problem holds only what the task's goal can depend on
(objects of its class, the receptacles that could hold them or are its
target, open receptacles), for the four goal templates of hiprl; others get
the whole knowledge state.

With `replan_every_step` off, the rest of a plan is kept as long as acting
went as the domain predicted and the detector learned nothing that changes a
fact the goal depends on (a new object or receptacle, an object's
container): replanning would start from the state the plan already
expected, so it would only cost time.

With a detector that knows no ids (a learned one), the Planner chooses where to stand
on its own map (`interaction_pose_near`; in a doorway's opening, `doorway_pose`), names
targets by image point (the Observer's), tries another cell where walking to such a
location or acting from it failed, and believes the simulator's "already open" and
"already closed"; a door it opened at a point it closes at that point.

It returns, as a status and never an exception: goal_reached (the goal holds:
the planner's empty plan), impossible (unsolvable from what is known),
budget_exhausted, or planner_failed (timeout or error, with the planner's
message).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from hiprl.controllers.acting import Actor, BudgetExhausted
from hiprl.controllers.answerer import room_of, room_regions
from hiprl.controllers.navigator import Navigator
from hiprl.controllers.observer import Observer
from hiprl.controllers.search import UNREACHABLE
from hiprl.knowledge import (
    FREE,
    OCCUPIED,
    Goal,
    InteractionWriter,
    KnowledgeView,
    KnownObject,
    KnownReceptacle,
    SpaceView,
)
from hiprl.ontology import DOORWAY, IQUAD, Vocabulary, can_contain
from hiprl.planning import (
    CloseObject,
    GotoLocation,
    ObjectState,
    OpenObject,
    PickupObject,
    Planner,
    PlanningProblem,
    PlanningState,
    PlanStatus,
    PutObject,
    ReceptacleState,
    build_problem,
    load_goal,
)
from hiprl.sim.types import CAMERA_HEIGHT, FIELD_OF_VIEW, GRID_SIZE, HORIZONS, INTERACTION_DISTANCE, AgentPose

PLANNER_STATUSES = ("goal_reached", "impossible", "budget_exhausted", "planner_failed")

#: For each goal template this controller knows the meaning of, which receptacle classes
#: the goal can depend on besides open receptacles and those holding objects of the class.
RELEVANT_RECEPTACLES: dict[str, Callable[[str, Goal], bool]] = {
    "iqa_existence": lambda rclass, goal: can_contain(rclass, goal.object_class),
    "iqa_counting": lambda rclass, goal: can_contain(rclass, goal.object_class),
    "iqa_contains": lambda rclass, goal: rclass == goal.receptacle_class,
    "vsp": lambda rclass, goal: rclass == goal.receptacle_class,
    "eqa": lambda rclass, goal: rclass in (goal.object_class, DOORWAY),
}
#: Ids of the objects `search_unseen` assumes; a plan never gets to pick one up, since
#: opening its receptacle checks it, which changes the facts and so replans.
UNSEEN_PREFIX = "unseen-in|"
#: A doorway frame's box is its wall's normal thinner than this share of its other side.
DOORWAY_DEPTH_RATIO = 0.6
#: Cells from a doorway frame's centre (either way) that its standing cell may be.
DOORWAY_SEARCH = 1
#: Locations chosen on the map for a receptacle that may fail (the walk there, or the act on it
#: from there) before it is unreachable.
MAP_POSE_ATTEMPTS = 3
#: A pose chosen on the map sees the box's centre at least this far inside the image's edge.
VIEW_MARGIN_DEGREES = 5.0
#: The simulator's replies to an open or close of something already in that state, and the
#: state they tell (opened or not).
ALREADY = {"already open": True, "already closed": False}
_FAILED = {PlanStatus.TIMEOUT: "planner_failed", PlanStatus.ERROR: "planner_failed"}


@dataclass(frozen=True)
class PlannerResult:
    status: str  # one of PLANNER_STATUSES
    steps: int  # primitive actions taken
    plans: int  # planner calls made
    message: str = ""
    actions: tuple[str, ...] = ()  # the plan actions executed, in PDDL
    failures: tuple[str, ...] = ()  # "action: reason" for each action that did not succeed
    # for each executed action, the receptacle records a GotoLocation goes to (empty for the others,
    # whose PDDL names their records): what a walk was for, which its location's name does not say
    destinations: tuple[tuple[str, ...], ...] = ()


@dataclass
class _Plan:
    problem: PlanningProblem
    locations: dict[str, AgentPose]
    receptacles_at: dict[str, list[str]]
    steps: list = field(default_factory=list)


def _pose_key(pose: AgentPose) -> tuple:
    return pose.cell, round(pose.rotation) % 360, pose.horizon


def _location_name(key: tuple) -> str:
    """A name that stays the same across replans, so that a planner may keep what it
    derived from the unchanged part of the problem."""
    (i, j), rotation, horizon = key
    return "loc_" + "_".join(f"m{-v}" if v < 0 else str(v) for v in (i, j, rotation, horizon))


def _clear_of_obstacles(cells: np.ndarray) -> np.ndarray:
    """Free cells none of whose eight neighbours is occupied on the map."""
    padded = np.pad(cells == OCCUPIED, 1)
    rows, cols = cells.shape
    near = np.zeros(cells.shape, dtype=bool)
    for da in (0, 1, 2):
        for db in (0, 1, 2):
            near |= padded[da:da + rows, db:db + cols]
    return (cells == FREE) & ~near


@dataclass(frozen=True)
class MapCells:
    """What choosing a pose on the map reads of one map: every cell's centre, the free cells,
    and the free cells clear of obstacles all round. A planning state places all its
    receptacles on the same map, so it computes these once for all of them."""

    xs: np.ndarray
    zs: np.ndarray
    free: np.ndarray
    clear: np.ndarray

    @classmethod
    def of(cls, space: SpaceView) -> MapCells:
        cells = space.cells
        xs, zs = space.frame.cell_centres()
        return cls(xs=xs, zs=zs, free=cells == FREE, clear=_clear_of_obstacles(cells))


def interaction_pose_near(view: KnowledgeView, receptacle: KnownReceptacle,
                          reachable: np.ndarray | None = None,
                          excluded: Iterable[tuple[int, int]] = (),
                          map_cells: MapCells | None = None) -> AgentPose | None:
    """A pose on a free cell within reach of a receptacle's box, facing it, for
    receptacles the detector gave no interaction pose (no layout id); None where the map
    has no cell for it.

    The nearest free cell is often floor seen at the furniture's foot, where the agent's
    body does not fit; a cell clear of mapped obstacles all around is chosen when one is
    within reach. With `reachable` (cells the agent can walk to on its map), cells among
    them come first: a cell the map walls off is a walk that fails, and its location leaves
    the plan. Among those, cells from which a heading of the grid has the box's centre in the
    frame come first: the nearest cell often sees it 40 degrees off every heading, outside
    the image, where acting by image point finds nothing to act on. Cells of `excluded`
    (where acting on this receptacle already failed) are never chosen. `map_cells`: the
    view's map as MapCells.of gives it, when the caller has it already."""
    space = view.space
    box = receptacle.record.box
    map_cells = map_cells if map_cells is not None else MapCells.of(space)
    xs, zs = map_cells.xs, map_cells.zs
    cx, cy, cz = box.centre
    gap = np.hypot(np.maximum(np.maximum(box.min[0] - xs, xs - box.max[0]), 0),
                   np.maximum(np.maximum(box.min[2] - zs, zs - box.max[2]), 0))
    within_reach = gap <= INTERACTION_DISTANCE - GRID_SIZE
    for cell in excluded:
        if space.frame.contains(cell):
            within_reach[space.frame.index(cell)] = False
    clear, free = map_cells.clear, map_cells.free
    walkable = reachable if reachable is not None else np.ones_like(free)
    bearing = np.degrees(np.arctan2(cx - xs, cz - zs))
    in_view = np.abs((bearing + 45) % 90 - 45) <= FIELD_OF_VIEW / 2 - VIEW_MARGIN_DEGREES
    tiers = (clear & walkable & in_view, clear & walkable, free & walkable & in_view, free & walkable, clear, free)
    candidates = next((within_reach & tier for tier in tiers if (within_reach & tier).any()), None)
    if candidates is None:
        return None
    a, b = np.unravel_index(np.argmin(np.where(candidates, gap, np.inf)), gap.shape)
    x, z = float(xs[a, b]), float(zs[a, b])
    rotation = int(round(math.degrees(math.atan2(cx - x, cz - z)) / 90) * 90) % 360
    pitch = math.degrees(math.atan2(CAMERA_HEIGHT - cy, max(math.hypot(cx - x, cz - z), 1e-6)))
    horizon = min(HORIZONS, key=lambda h: abs(h - pitch))
    return AgentPose(x=x, z=z, rotation=rotation, horizon=horizon)


def doorway_pose(view: KnowledgeView, receptacle: KnownReceptacle, here: AgentPose) -> AgentPose | None:
    """Where to look through a doorway the detector gave no pose (no layout id): standing in its
    opening, on the cell nearest its frame's centre that the map does not call occupied (within
    DOORWAY_SEARCH cells), level, facing away from `here` across the wall (the agent sees a
    doorway from one side; `_look_back` turns to the other). A pose merely within reach of the
    frame, as for furniture, would count a doorway in view as looked through from the room the
    agent stands in. The wall's normal is the frame box's thinner side when the box says so
    clearly (a frame is a wall's thickness deep and a doorway wide); else, from one view, the
    way from `here` to it. None when every cell near the centre is occupied."""
    space = view.space
    cx, _, cz = receptacle.record.box.centre
    sx, _, sz = receptacle.record.box.size
    a, b = space.frame.index((round(cx / GRID_SIZE), round(cz / GRID_SIZE)))
    candidates = [(abs(da) + abs(db), da, db) for da in range(-DOORWAY_SEARCH, DOORWAY_SEARCH + 1)
                  for db in range(-DOORWAY_SEARCH, DOORWAY_SEARCH + 1)
                  if 0 <= a + da < space.frame.shape[0] and 0 <= b + db < space.frame.shape[1]
                  and space.cells[a + da, b + db] != OCCUPIED]
    if not candidates:
        return None
    _, da, db = min(candidates)
    x, z = space.frame.cell((a + da, b + db))
    dx, dz = cx - here.x, cz - here.z
    if min(sx, sz) < DOORWAY_DEPTH_RATIO * max(sx, sz):
        along_x = sx < sz
    else:
        along_x = abs(dx) >= abs(dz)
    rotation = (90 if dx >= 0 else 270) if along_x else (0 if dz >= 0 else 180)
    return AgentPose(x=x * GRID_SIZE, z=z * GRID_SIZE, rotation=rotation, horizon=0)


class PlannerController:
    """Owns the interaction section: it is the controller that acts on objects."""

    def __init__(self, view: KnowledgeView, writer: InteractionWriter, actor: Actor, navigator: Navigator,
                 observer: Observer, planner: Planner, domain_text: str, timeout: float = 10.0,
                 replan_every_step: bool = False, max_plans: int = 400, prune: bool = True,
                 search_unseen: bool = True, vocabulary: Vocabulary = IQUAD):
        self.view = view
        self.writer = writer
        self.actor = actor
        self.navigator = navigator
        self.observer = observer
        self.planner = planner
        self.domain_text = domain_text
        self.timeout = timeout
        self.replan_every_step = replan_every_step
        self.max_plans = max_plans
        self.prune = prune
        # VSP with no object of the task's class known: assume one in each closed, unchecked
        # receptacle that can hold it, so that the plan opens the nearest and looks (the paper's
        # planner looks wherever "it has observed a location where the object can be").
        self.search_unseen = search_unseen
        self.vocabulary = vocabulary  # the classes the scene's problems are typed in
        self.plans = 0
        self._failure = ""
        # Cells of the failed locations chosen on the map for each receptacle (`_note_failed_location`).
        self._failed_cells: dict[str, list[tuple[int, int]]] = {}
        self._opened_at: dict[str, tuple[AgentPose, tuple[float, float]]] = {}  # pose and point of each opening

    # --- knowledge -> planning state ------------------------------------------------

    def _relevant(self, searched: frozenset[str]) -> tuple[Callable[[KnownReceptacle], bool],
                                                         Callable[[KnownObject], bool]]:
        """What the goal can depend on, for the goal templates whose meaning is known here;
        leaving the rest out of the problem keeps it small (grounding grows with locations
        squared). An open receptacle always matters: every goal wants them all closed, and so
        does every receptacle of `searched` (`_search_places`)."""
        goal = self.view.goal
        if not self.prune or goal.template not in RELEVANT_RECEPTACLES:
            return (lambda _: True), (lambda _: True)
        wanted = [o for o in self.view.objects() if o.object_class == goal.object_class]
        containers = {o.container for o in wanted}
        capable = RELEVANT_RECEPTACLES[goal.template]
        return ((lambda r: r.status.opened or r.record_id in containers or r.record_id in searched
                 or capable(r.receptacle_class, goal)),
                (lambda o: o.held or o.object_class == goal.object_class))

    def _search_places(self) -> frozenset[str]:
        """The receptacles an unseen object of a VSP task's class is assumed to be in (see
        `search_unseen`): closed ones that can hold it, but not of the target class; none once
        one of the class is known or held."""
        goal = self.view.goal
        if not self.search_unseen or goal.template != "vsp":
            return frozenset()
        usable = [o for o in self.view.objects()
                  if o.object_class == goal.object_class and o.record_id not in self.view.abandoned_objects
                  and not self._done_before_acting(o)]
        if usable:
            return frozenset()
        # Not a receptacle of the target class: a VSP task never starts with its object there
        # (hiprl.tasks.vsp), and an object assumed there would make the goal hold at once.
        return frozenset(k.record_id for k in self.view.receptacles()
                         if k.record.openable and not k.status.opened and not k.status.checked
                         and not k.status.unreachable and can_contain(k.receptacle_class, goal.object_class)
                         and k.receptacle_class != goal.receptacle_class)

    def _subjects_elsewhere(self) -> frozenset[str]:
        """The records of an EQA question's subject class that stand, by the furniture of their
        room (`answerer.room_of`), in a room of another type than the question names ("the sofa
        in the bedroom"): they are not the subject, so planning leaves them out and the search
        goes on."""
        goal = self.view.goal
        if goal.template != "eqa" or goal.room is None:
            return frozenset()
        furniture = [k for k in self.view.receptacles() if k.receptacle_class != DOORWAY]
        candidates = [k for k in furniture if k.receptacle_class == goal.object_class]
        if not candidates:
            return frozenset()
        regions = room_regions(self.view)
        return frozenset(k.record_id for k in candidates if room_of(k, furniture, regions) != goal.room)

    def _done_before_acting(self, known: KnownObject) -> bool:
        """Whether a VSP belief says the task was done before the agent did it: an object of the
        task's class in a receptacle of its target class that the agent did not put there. A
        VSP task never starts done (hiprl.tasks.vsp), so that belief is a detection's error (a
        false detection, or a true one given the wrong container): planning leaves the object
        out, else the goal would hold on it with nothing done. It never holds under GT detections."""
        goal = self.view.goal
        if (goal.template != "vsp" or known.object_class != goal.object_class or known.container is None
                or known.record_id in self.view.placed_objects):
            return False
        return self.view.receptacle(known.container).receptacle_class == goal.receptacle_class

    def _facts(self) -> frozenset:
        """The detected facts a plan rests on: relevant receptacles, and relevant objects
        with their containers. The plan is kept while these stay as they were."""
        searched = self._search_places()
        relevant_receptacle, relevant_object = self._relevant(searched)
        elsewhere = self._subjects_elsewhere()
        return frozenset([k.record_id for k in self.view.receptacles()
                          if relevant_receptacle(k) and k.record_id not in elsewhere]
                         + [(k.record_id, k.container) for k in self.view.objects() if relevant_object(k)]
                         + [("search", r) for r in searched])

    def planning_state(self) -> tuple[PlanningState, dict[str, AgentPose], dict[str, list[str]]]:
        here = self.actor.pose
        poses: dict[tuple, AgentPose] = {_pose_key(here): here}
        located: list[tuple[KnownReceptacle, tuple]] = []
        searched = self._search_places()
        relevant_receptacle, relevant_object = self._relevant(searched)
        elsewhere = self._subjects_elsewhere()
        reachable = self.navigator.reachable_from(here)
        # Read once for all receptacles placed on the map, and only if one is (GT poses need none).
        map_cells = functools.cache(lambda: MapCells.of(self.view.space))
        for known in self.view.receptacles():
            if known.status.unreachable or not relevant_receptacle(known) or known.record_id in elsewhere:
                continue
            pose = self._receptacle_pose(known, here, reachable, map_cells)
            if pose is None or not self.navigator.frame.contains(pose.cell):
                continue
            poses.setdefault(_pose_key(pose), pose)
            located.append((known, _pose_key(pose)))
        keys = list(poses)
        table = self.navigator.distances([poses[k] for k in keys])
        reachable = {k for k, steps in zip(keys, table[0]) if steps != UNREACHABLE}
        names = {k: _location_name(k) for k in keys if k in reachable}
        # A pair with no path (possible on a partial map) gets a cost no plan would choose.
        worst = int(table[table != UNREACHABLE].max(initial=0)) * 10 + 1000
        distances = {(names[a], names[b]): int(table[i, j]) if table[i, j] != UNREACHABLE else worst
                     for i, a in enumerate(keys) if a in names for j, b in enumerate(keys) if b in names}
        receptacles, receptacles_at = [], {}
        for known, key in located:
            if key not in names:
                continue
            receptacles.append(ReceptacleState(
                id=known.record_id, receptacle_class=known.receptacle_class, location=names[key],
                openable=known.record.openable, opened=known.status.opened, checked=known.status.checked,
                full=known.status.full))
            receptacles_at.setdefault(names[key], []).append(known.record_id)
        included = {r.id for r in receptacles}
        objects = []
        for known in self.view.objects():
            if (known.record_id in self.view.abandoned_objects or not relevant_object(known)
                    or self._done_before_acting(known)):
                continue
            if known.held or known.container in included:
                objects.append(ObjectState(id=known.record_id, object_class=known.object_class,
                                           receptacle=None if known.held else known.container))
        objects += [ObjectState(id=f"{UNSEEN_PREFIX}{r}", object_class=self.view.goal.object_class, receptacle=r)
                    for r in sorted(searched & included)]
        held = self.view.held
        state = PlanningState(agent_location=names[_pose_key(here)], locations=tuple(names.values()),
                              distances=distances, receptacles=tuple(receptacles), objects=tuple(objects),
                              held=held.record_id if held is not None else None)
        return state, {names[k]: poses[k] for k in names}, receptacles_at

    def _receptacle_pose(self, known: KnownReceptacle, here: AgentPose, reachable: np.ndarray,
                         map_cells: Callable[[], MapCells]) -> AgentPose | None:
        """Where the agent stands to act on a receptacle: where it opened it, else the layout's
        pose (GT perception), else one chosen on the map (`map_cells()`) among the `reachable`
        cells where it can; None where there is none."""
        opened_from = self._opened_at.get(known.record_id)
        if opened_from is not None:
            # A door this agent opened by image point is closed from where it was opened: its
            # record's box grows as the open door is seen, and a pose chosen afresh from it may
            # show only a neighbouring door (left open, the task fails).
            return opened_from[0]
        if known.record.interaction_pose is not None:
            return known.record.interaction_pose
        if known.receptacle_class == DOORWAY:
            return doorway_pose(self.view, known, here)
        return interaction_pose_near(self.view, known, reachable, self._failed_cells.get(known.record_id, ()),
                                      map_cells())

    def _plan(self):
        goal = self.view.goal
        if goal is None:
            raise ValueError("the planner needs a goal in the knowledge state")
        with self.actor.timed("planning state"):
            state, locations, receptacles_at = self.planning_state()
            template = load_goal(goal.template)
            bindings = {"object_type": goal.object_class, "subject_type": goal.object_class,
                        "receptacle_type": goal.receptacle_class}
            problem = build_problem(state, template, vocabulary=self.vocabulary,
                                    **{k: v for k, v in bindings.items() if k in template.placeholders})
        with self.actor.timed("planner"):
            result = self.planner.solve(self.domain_text, problem.text, timeout=self.timeout)
        self.plans += 1
        return result, _Plan(problem, locations, receptacles_at, list(problem.resolved_plan(result)))

    # --- acting -------------------------------------------------------------------------

    def _note_failed_location(self, receptacle_id: str, cell: tuple[int, int], final: bool = False) -> None:
        """The walk to a receptacle's location at `cell` failed, or acting on it from there did.
        A location this controller chose on the map (`interaction_pose_near`) is a guess: the
        map refines as the agent walks (a refused step marks its cell), and from another cell
        the detector may see the receptacle it missed, or see it nearer. So the next plan picks
        another cell, never this one, up to `MAP_POSE_ATTEMPTS` times. A location the detector
        gave is final, and so is one that is `final` for another reason (where the agent opened
        the receptacle, which it must close from there)."""
        known = self.view.receptacle(receptacle_id)
        failed = self._failed_cells.setdefault(receptacle_id, [])
        failed.append(cell)
        if final or known.record.interaction_pose is not None or len(failed) >= MAP_POSE_ATTEMPTS:
            self.writer.set_status(receptacle_id, unreachable=True)

    def _note_failed_pickup(self, object_id: str, container: str | None) -> None:
        """A pickup failed. From another cell of its receptacle's location chosen on the map,
        the object may be seen, or seen nearer (`_note_failed_location`); the object is given
        up once its receptacle is, or at once where the location is not a guess (the
        detector's, or where the agent opened the receptacle)."""
        record = self.view.receptacle(container).record if container is not None else None
        if record is not None and record.interaction_pose is None and container not in self._opened_at:
            self._note_failed_location(container, self.actor.pose.cell)
            if not self.view.receptacle(container).status.unreachable:
                return
        self.writer.abandon_object(object_id)

    def _target(self, record, record_class: str) -> dict | None:
        """How an interaction names a record's object: by the detector's id when it knows one
        (GT), else by the image point of the current view's detection of it (a learned
        detector knows no ids); None when the view shows nothing of it."""
        if record.instance_id is not None:
            return {"object_id": record.instance_id}
        point = self.observer.point_at(record_class, record.box)
        return {"point": point} if point is not None else None

    def _look_back(self) -> None:
        """Standing in a doorway, look into the room behind as well: a doorway's pose faces one of
        the two rooms it joins, and looking through it means seeing both."""
        for _ in range(2):
            self.actor.step("RotateRight")
        self.observer.look()

    def _execute(self, action, plan: _Plan) -> bool:
        """Carry out one plan action; update the interaction section as the domain says."""
        if isinstance(action, GotoLocation):
            result = self.navigator.go_to(plan.locations[action.end])
            opening_next = bool(plan.steps) and isinstance(plan.steps[0], OpenObject) and result.arrived
            if not opening_next:  # else the view with the door open, from this same pose, comes next
                self.observer.look()
            arrived_at = plan.receptacles_at.get(action.end, [])
            if result.arrived and any(self.view.receptacle(r).receptacle_class == DOORWAY for r in arrived_at):
                self._look_back()
            self._failure = result.reason
            for receptacle_id in plan.receptacles_at.get(action.end, []):
                if not result.arrived:
                    self._note_failed_location(receptacle_id, plan.locations[action.end].cell)
                    continue
                known = self.view.receptacle(receptacle_id)
                if not known.record.openable or known.status.opened:
                    self.writer.set_status(receptacle_id, checked=True)
            return result.arrived
        if isinstance(action, (OpenObject, CloseObject, PutObject)):
            known = self.view.receptacle(action.receptacle)
            opened_here = self._opened_at.get(action.receptacle)
            at_opening_point = opened_here is not None and opened_here[0] == self.actor.pose
            if at_opening_point:
                # The door this agent opened from here is where it pointed then; a detection
                # matched afresh may be a neighbouring door, which leaves this one open.
                target = {"point": opened_here[1]}
            else:
                target = self._target(known.record, known.receptacle_class)
            if target is None:
                self._note_failed_location(action.receptacle, self.actor.pose.cell)
                self._failure = "nothing of it in view to act on"
                return False
            step = self.actor.step(type(action).__name__, **target)
            if isinstance(action, CloseObject) and at_opening_point and not step.success:
                # Swung open, a door may have left the point it was opened at, uncovering another
                # door ("already closed") or nothing: the reply is not about this one, which is
                # named afresh from the view.
                fresh = self._target(known.record, known.receptacle_class)
                if fresh is not None and fresh != target:
                    step = self.actor.step("CloseObject", **fresh)
            self._failure = step.error
            if isinstance(action, OpenObject) and step.success:
                self.writer.set_status(action.receptacle, opened=True, checked=True)
                if "point" in target:
                    self._opened_at[action.receptacle] = (self.actor.pose, target["point"])
                self.observer.look()
            elif isinstance(action, CloseObject) and step.success:
                self.writer.set_status(action.receptacle, opened=False)
                self._opened_at.pop(action.receptacle, None)
            elif isinstance(action, PutObject) and step.success:
                self.writer.put(action.receptacle)
                self.writer.set_status(action.receptacle, full=True)  # the domain's effect: one object each
            elif isinstance(action, PutObject) and "full" in step.error.lower():
                self.writer.set_status(action.receptacle, full=True)
            elif step.error in ALREADY:
                # What the point showed is already as the action would leave it: with records
                # from a learned detector, mostly a second record of a door this agent opened
                # (and so looked into) or closed, whose state the reply now tells.
                opened = ALREADY[step.error]
                self.writer.set_status(action.receptacle, opened=opened, **({"checked": True} if opened else {}))
            elif not step.success:
                self._note_failed_location(action.receptacle, self.actor.pose.cell, final=at_opening_point)
            return step.success
        if isinstance(action, PickupObject):
            known = self.view.object(action.obj)
            target = self._target(known.record, known.object_class)
            if target is None:
                self._failure = "nothing of it in view to act on"
            else:
                step = self.actor.step("PickupObject", **target)
                self._failure = step.error
                if step.success:
                    self.writer.pick_up(action.obj)
                    return True
            self._note_failed_pickup(action.obj, known.container)
            return False
        raise ValueError(f"the planner controller cannot execute {action!r}")

    def run(self, max_steps: int | None = None) -> PlannerResult:
        """Plan, act and replan until the goal holds, is impossible, or steps run out."""
        start, executed, failures, destinations = self.actor.steps, [], [], []
        plan: _Plan | None = None

        def done(status: str, message: str = "") -> PlannerResult:
            return PlannerResult(status, self.actor.steps - start, self.plans, message, tuple(executed),
                                 tuple(failures), tuple(destinations))

        try:
            while True:
                if max_steps is not None and self.actor.steps - start >= max_steps:
                    return done("budget_exhausted", f"planner step budget of {max_steps} spent")
                if plan is None or not plan.steps:
                    if self.plans >= self.max_plans:
                        return done("planner_failed", f"no end after {self.max_plans} plans")
                    result, plan = self._plan()
                    if result.status == PlanStatus.GOAL_ALREADY_TRUE:
                        return done("goal_reached")
                    if result.status == PlanStatus.UNSOLVABLE:
                        return done("impossible", result.message)
                    if result.status in _FAILED:
                        return done(_FAILED[result.status], f"{result.status}: {result.message}")
                    if not plan.steps:
                        return done("goal_reached")
                    facts = self._facts()
                action = plan.steps.pop(0)
                executed.append(action.to_pddl())
                destinations.append(tuple(plan.receptacles_at.get(action.end, []))
                                    if isinstance(action, GotoLocation) else ())
                succeeded = self._execute(action, plan)
                if not succeeded:
                    failures.append(f"{executed[-1]}: {self._failure}")
                if not succeeded or self.replan_every_step or self._facts() != facts:
                    plan = None
        except BudgetExhausted as stop:
            return done("budget_exhausted", str(stop))
