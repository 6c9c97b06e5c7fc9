"""What a planner returns: a status, the plan as typed actions, its cost and time."""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, field, fields, replace
from typing import ClassVar


class PlanStatus(str, enum.Enum):
    SOLVED = "solved"
    GOAL_ALREADY_TRUE = "goal_already_true"  # solved by the empty plan
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    ERROR = "error"

    def __str__(self) -> str:
        return self.value

    @property
    def has_plan(self) -> bool:
        return self in (PlanStatus.SOLVED, PlanStatus.GOAL_ALREADY_TRUE)


@dataclass(frozen=True)
class PlanAction:
    """One step of a plan in the domain's terms; arguments are PDDL names until `resolved`."""

    pddl_name: ClassVar[str]

    def to_pddl(self) -> str:
        return "(" + " ".join([self.pddl_name, *(getattr(self, f.name) for f in fields(self))]) + ")"

    def resolved(self, to_id: Callable[[str], str]) -> PlanAction:
        """The same action with every argument mapped, e.g. PDDL names back to simulator ids."""
        return replace(self, **{f.name: to_id(getattr(self, f.name)) for f in fields(self)})


@dataclass(frozen=True)
class GotoLocation(PlanAction):
    pddl_name: ClassVar[str] = "gotolocation"
    agent: str
    start: str
    end: str


@dataclass(frozen=True)
class OpenObject(PlanAction):
    pddl_name: ClassVar[str] = "openobject"
    agent: str
    location: str
    receptacle: str


@dataclass(frozen=True)
class CloseObject(PlanAction):
    pddl_name: ClassVar[str] = "closeobject"
    agent: str
    location: str
    receptacle: str


@dataclass(frozen=True)
class PickupObject(PlanAction):
    pddl_name: ClassVar[str] = "pickupobject"
    agent: str
    location: str
    obj: str
    receptacle: str


@dataclass(frozen=True)
class PutObject(PlanAction):
    pddl_name: ClassVar[str] = "putobject"
    agent: str
    location: str
    otype: str
    obj: str
    receptacle: str


ACTION_TYPES: dict[str, type[PlanAction]] = {
    cls.pddl_name: cls for cls in (GotoLocation, OpenObject, CloseObject, PickupObject, PutObject)
}


def parse_action(text: str) -> PlanAction | None:
    """The typed action of a PDDL action string, or None for an action outside the HIP-RL domain."""
    name, *args = text.strip().strip("()").lower().split()
    cls = ACTION_TYPES.get(name)
    if cls is None or len(args) != len(fields(cls)):
        return None
    return cls(*args)


@dataclass(frozen=True)
class PlanResult:
    status: PlanStatus
    actions: tuple[str, ...] = ()
    cost: float | None = None
    seconds: float = 0.0
    message: str = ""
    planner: str = ""
    plan: tuple[PlanAction, ...] = field(init=False)

    def __post_init__(self):
        object.__setattr__(self, "status", PlanStatus(self.status))
        typed = tuple(parse_action(a) for a in self.actions)
        object.__setattr__(self, "plan", typed if all(typed) else ())

    @property
    def solved(self) -> bool:
        """True when there is a plan to follow (possibly empty: the goal already holds)."""
        return self.status.has_plan
