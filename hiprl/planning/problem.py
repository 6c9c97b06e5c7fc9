"""The problem writer: a knowledge-state snapshot and a goal template in, PDDL problem text out.

A pure function of its inputs, independent of the simulator. Simulator ids
such as "Cabinet|+00.68|+02.02|-02.46" or "Mug|1" are not PDDL names, so the
writer gives every location, receptacle and object a legal name ("+" -> "p",
"-" -> "m", anything else -> "_", lower case, a numeric suffix on a clash) and
returns the mapping with the text, so that plan steps can be resolved back to
the objects they act on (`PlanningProblem.resolve`).

The text is lower case and in the section order the planners want, so
normalising it is a no-op (see pddl.normalise_problem's fast path).

Classes are typed in a vocabulary (hiprl.ontology): IQUAD's by default, EQA's for
the houses, where furniture and doorways are receptacles holding nothing.

Only the locations something can happen at are written (the agent's, and
those of receptacles and known objects): the planner grounds one GotoLocation
per ordered pair, so every extra location costs grounding time for nothing.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field

from hiprl.ontology import IQUAD, OPENABLE_CLASSES, Vocabulary
from hiprl.planning.goals import GoalTemplate, load_goal, type_constant
from hiprl.planning.result import PlanAction, PlanResult

AGENT = "agent0"
DOMAIN_NAME = "qa_vsp_task"
#: Words some planners' grammars reserve (PDDL keywords, PDDL+ and temporal terms): never used as names.
RESERVED_WORDS = frozenset(
    {
        "and",
        "or",
        "not",
        "imply",
        "when",
        "forall",
        "exists",
        "either",
        "object",
        "number",
        "increase",
        "decrease",
        "assign",
        "scale-up",
        "scale-down",
        "minimize",
        "maximize",
        "start",
        "end",
        "at",
        "over",
        "all",
        "total-time",
        "total-cost",
        "define",
        "domain",
        "problem",
        "process",
        "event",
        "preference",
    }
)


@dataclass(frozen=True)
class ReceptacleState:
    id: str
    receptacle_class: str  # a receptacle class of the vocabulary: Cabinet, Fridge, TableTop, ...
    location: str
    openable: bool | None = None  # None: as the IQUAD class is (ontology.OPENABLE_CLASSES)
    opened: bool = False
    checked: bool = False
    full: bool = False

    @property
    def is_openable(self) -> bool:
        return self.receptacle_class in OPENABLE_CLASSES if self.openable is None else self.openable


@dataclass(frozen=True)
class ObjectState:
    id: str
    object_class: str  # an object class of the vocabulary (IQUAD's small objects)
    receptacle: str | None  # id of the receptacle holding it; None while the agent holds it
    location: str | None = None  # where it can be picked up from; None: its receptacle's location


@dataclass(frozen=True)
class PlanningState:
    """What the agent knows, as the planner needs it.

    `distances` holds primitive-step path lengths between locations; a pair may
    be given in either order (paths are taken as symmetric when only one is).
    """

    agent_location: str
    locations: tuple[str, ...]
    distances: Mapping[tuple[str, str], int]
    receptacles: tuple[ReceptacleState, ...] = ()
    objects: tuple[ObjectState, ...] = ()
    held: str | None = None

    def distance(self, a: str, b: str) -> int:
        if a == b:
            return 0
        value = self.distances.get((a, b), self.distances.get((b, a)))
        if value is None:
            raise ValueError(f"planning state has no distance between locations {a!r} and {b!r}")
        if not isinstance(value, int) or isinstance(value, bool) or value < 0:
            raise ValueError(f"distance {a!r}-{b!r} must be a non-negative integer, got {value!r}")
        return value

    def relevant_locations(self) -> tuple[str, ...]:
        wanted = {self.agent_location}
        wanted.update(r.location for r in self.receptacles)
        wanted.update(o.location for o in self.objects if o.location is not None and o.receptacle is not None)
        return tuple(loc for loc in self.locations if loc in wanted)


@dataclass
class NameMap:
    """Simulator ids <-> legal PDDL names, one namespace for the whole problem."""

    to_pddl: dict[str, str] = field(default_factory=dict)
    to_id: dict[str, str] = field(default_factory=dict)

    def add(self, identifier: str) -> str:
        if identifier in self.to_pddl:
            return self.to_pddl[identifier]
        base = _legal_name(identifier)
        name, suffix = base, 1
        while name in self.to_id or name in RESERVED_WORDS:
            name, suffix = f"{base}_{suffix}", suffix + 1
        self.to_pddl[identifier], self.to_id[name] = name, identifier
        return name

    def id_of(self, pddl_name: str) -> str:
        """The id a PDDL name stands for (names the writer made up, like agent0, stand for themselves)."""
        return self.to_id.get(pddl_name.lower(), pddl_name)


@dataclass(frozen=True)
class PlanningProblem:
    text: str
    names: NameMap

    def resolve(self, action: PlanAction) -> PlanAction:
        """A plan step with simulator ids in place of PDDL names."""
        return action.resolved(self.names.id_of)

    def resolved_plan(self, result: PlanResult) -> tuple[PlanAction, ...]:
        return tuple(self.resolve(step) for step in result.plan)


def build_problem(
    state: PlanningState,
    goal: GoalTemplate | str,
    *,
    domain_name: str = DOMAIN_NAME,
    problem_name: str = "hiprl_state",
    vocabulary: Vocabulary = IQUAD,
    **bindings: str,
) -> PlanningProblem:
    """The PDDL problem for `state` and `goal` (a template, a template name or path, or goal
    text), with the classes of `vocabulary` as its rtype and otype constants."""
    goal_text = _goal_text(goal, bindings, vocabulary)
    _check(state, vocabulary)
    names = NameMap()
    for reserved in (AGENT, *map(type_constant, vocabulary.classes)):
        names.add(reserved)
    locations = state.relevant_locations()
    loc = {name: names.add(name) for name in locations}
    rec = {r.id: names.add(r.id) for r in state.receptacles}
    obj = {o.id: names.add(o.id) for o in state.objects}

    objects = [
        f"{AGENT} - agent",
        _typed(loc.values(), "location"),
        _typed(rec.values(), "receptacle"),
        _typed(obj.values(), "object"),
        _typed(map(type_constant, vocabulary.receptacle_classes), "rtype"),
        _typed(map(type_constant, vocabulary.object_classes), "otype"),
    ]
    init = [f"(atlocation {AGENT} {loc[state.agent_location]})"]
    if state.held is not None:
        init += [f"(holds {AGENT} {obj[state.held]})", f"(holdsany {AGENT})"]
    for r in state.receptacles:
        name = rec[r.id]
        init.append(f"(receptacleatlocation {name} {loc[r.location]})")
        init.append(f"(receptacletype {name} {type_constant(r.receptacle_class)})")
        init += [
            f"({fact} {name})"
            for fact, holds in (
                ("openable", r.is_openable),
                ("opened", r.opened),
                ("checked", r.checked),
                ("full", r.full),
            )
            if holds
        ]
    receptacle_location = {r.id: r.location for r in state.receptacles}
    for o in state.objects:
        init.append(f"(objecttype {obj[o.id]} {type_constant(o.object_class)})")
        if o.receptacle is not None:
            where = o.location if o.location is not None else receptacle_location[o.receptacle]
            init.append(f"(inreceptacle {obj[o.id]} {rec[o.receptacle]})")
            init.append(f"(objectatlocation {obj[o.id]} {loc[where]})")
    for rclass, oclasses in vocabulary.can_contain.items():
        init += [
            f"(cancontain {type_constant(rclass)} {type_constant(oclass)})"
            for oclass in vocabulary.object_classes
            if oclass in oclasses
        ]
    init += [f"(= (distance {loc[a]} {loc[b]}) {state.distance(a, b)})" for a in locations for b in locations]
    init.append("(= (total-cost) 0)")

    text = "\n".join(
        [
            f"(define (problem {problem_name})",
            f"  (:domain {domain_name})",
            "  (:objects\n" + "\n".join(f"    {line}" for line in objects if line) + ")",
            "  (:init\n" + "\n".join(f"    {fact}" for fact in init) + ")",
            "  " + goal_text.strip().lower().replace("\n", "\n  "),
            "  (:metric minimize (total-cost))",
            ")",
            "",
        ]
    )
    return PlanningProblem(text=text, names=names)


def write_problem(state: PlanningState, goal: GoalTemplate | str, vocabulary: Vocabulary = IQUAD,
                  **bindings: str) -> str:
    """PDDL problem text; use `build_problem` to also get the id <-> name mapping."""
    return build_problem(state, goal, vocabulary=vocabulary, **bindings).text


def _goal_text(goal: GoalTemplate | str, bindings: dict[str, str], vocabulary: Vocabulary) -> str:
    if isinstance(goal, str) and "(" in goal:
        goal = GoalTemplate.from_text(goal)
    elif isinstance(goal, str):
        goal = load_goal(goal)
    return goal.render(vocabulary, **bindings)


def _check(state: PlanningState, vocabulary: Vocabulary) -> None:
    known_locations = set(state.locations)
    receptacle_ids = {r.id for r in state.receptacles}
    object_ids = {o.id for o in state.objects}
    if state.agent_location not in known_locations:
        raise ValueError(f"agent location {state.agent_location!r} is not among the state's locations")
    for r in state.receptacles:
        if r.receptacle_class not in vocabulary.receptacle_classes:
            raise ValueError(
                f"receptacle {r.id!r}: class {r.receptacle_class!r} is not a receptacle class of "
                f"{vocabulary.name.upper()} ({', '.join(vocabulary.receptacle_classes)})"
            )
        if r.location not in known_locations:
            raise ValueError(
                f"receptacle {r.id!r}: location {r.location!r} is not among the state's locations"
            )
    for o in state.objects:
        if o.object_class not in vocabulary.object_classes:
            raise ValueError(
                f"object {o.id!r}: class {o.object_class!r} is not one of {', '.join(vocabulary.object_classes)}"
            )
        if o.receptacle is None and o.id != state.held:
            raise ValueError(f"object {o.id!r} is in no receptacle but the agent does not hold it")
        if o.receptacle is not None:
            if o.receptacle not in receptacle_ids:
                raise ValueError(f"object {o.id!r}: unknown receptacle {o.receptacle!r}")
            if o.location is not None and o.location not in known_locations:
                raise ValueError(
                    f"object {o.id!r}: location {o.location!r} is not among the state's locations"
                )
    if state.held is not None and state.held not in object_ids:
        raise ValueError(f"held object {state.held!r} is not among the known objects")


def _typed(names, type_name: str) -> str:
    names = list(names)
    return f"{' '.join(names)} - {type_name}" if names else ""


def _legal_name(identifier: str) -> str:
    name = identifier.lower().replace("+", "p").replace("-", "m")
    name = re.sub(r"[^a-z0-9]+", "_", name).strip("_")
    return name if name[:1].isalpha() else f"x{name}"
