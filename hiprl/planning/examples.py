"""Seeded example knowledge states of kitchen size, for tests, benchmarks and trying planners out.

A room of `receptacles` receptacles in IQUAD's classes and rough proportions
(mostly cabinets, one fridge, microwave, sink and garbage can, some table tops
and stove burners), each with its own opening pose on a 0.25 m grid; path
distances are grid (Manhattan) steps between poses plus one step per quarter
turn, as an agent that walks the grid and turns would count them. Objects in
open receptacles are known, those behind closed doors are not, as after a
first scan of the room. `execute` applies a plan step to a state as the
domain's effects say, standing in for a perfect executor and detector.
"""

from __future__ import annotations

import random
from dataclasses import replace

from hiprl.ontology import CAN_CONTAIN, OPENABLE_CLASSES
from hiprl.planning.problem import ObjectState, PlanningState, ReceptacleState
from hiprl.planning.result import CloseObject, GotoLocation, OpenObject, PickupObject, PlanAction, PutObject

_SINGLES = ("Fridge", "Microwave", "Sink", "GarbageCan")


def receptacle_classes(count: int, rng: random.Random) -> list[str]:
    fixed = list(_SINGLES[: min(count, len(_SINGLES))])
    rest = count - len(fixed)
    tables = max(1, rest // 8) if rest else 0
    burners = min(4, max(0, rest - tables) // 6)
    cabinets = rest - tables - burners
    return fixed + ["TableTop"] * tables + ["StoveBurner"] * burners + ["Cabinet"] * cabinets


def example_state(
    receptacles: int, seed: int = 0, known_objects: int | None = None, positions: int | None = None
) -> PlanningState:
    """`positions`: how many distinct opening positions the receptacles share (default: one each;
    AI2-THOR's kitchens have about 0.7 per receptacle, e.g. 47 receptacles at 27 to 30)."""
    rng = random.Random(seed)
    positions = receptacles if positions is None else max(1, min(positions, receptacles))
    side = max(8, int((positions * 6) ** 0.5) + 4)  # grid cells a side
    agent_cell, *pose_cells = rng.sample([(x, z) for x in range(side) for z in range(side)], positions + 1)
    locations = ["start"] + [f"pose{i}" for i in range(positions)]
    position = dict(zip(locations, [agent_cell, *pose_cells]))
    pose_of = [f"pose{i if i < positions else rng.randrange(positions)}" for i in range(receptacles)]
    distances = {
        (a, b): _steps(position[a], position[b]) for i, a in enumerate(locations) for b in locations[i + 1 :]
    }
    states = []
    for index, cls in enumerate(receptacle_classes(receptacles, rng)):
        states.append(
            ReceptacleState(
                id=f"{cls}|{index}",
                receptacle_class=cls,
                location=pose_of[index],
                checked=cls not in OPENABLE_CLASSES and rng.random() < 0.5,
            )
        )
    objects = []
    open_receptacles = [
        r for r in states if r.receptacle_class not in OPENABLE_CLASSES and CAN_CONTAIN[r.receptacle_class]
    ]
    count = known_objects if known_objects is not None else max(1, receptacles // 5)
    for index in range(count if open_receptacles else 0):
        holder = rng.choice(open_receptacles)
        cls = rng.choice(sorted(CAN_CONTAIN[holder.receptacle_class]))
        objects.append(ObjectState(id=f"{cls}|{index}", object_class=cls, receptacle=holder.id))
    return PlanningState(
        agent_location="start",
        locations=tuple(locations),
        distances=distances,
        receptacles=tuple(states),
        objects=tuple(objects),
    )


def _steps(a: tuple[int, int], b: tuple[int, int]) -> int:
    dx, dz = abs(a[0] - b[0]), abs(a[1] - b[1])
    turns = (dx > 0) + (dz > 0)  # face along x, then along z
    return dx + dz + turns


def execute(state: PlanningState, step: PlanAction) -> PlanningState:
    """The state after a plan step (with simulator ids, see PlanningProblem.resolve), as the domain
    says it goes: what a perfect executor and detector would report back."""
    receptacles = {r.id: r for r in state.receptacles}
    objects = {o.id: o for o in state.objects}
    held = state.held
    location = state.agent_location
    if isinstance(step, GotoLocation):
        location = step.end
        for r in state.receptacles:
            if r.location == step.end and (not r.is_openable or r.opened):
                receptacles[r.id] = replace(r, checked=True)
    elif isinstance(step, OpenObject):
        receptacles[step.receptacle] = replace(receptacles[step.receptacle], opened=True, checked=True)
    elif isinstance(step, CloseObject):
        receptacles[step.receptacle] = replace(receptacles[step.receptacle], opened=False)
    elif isinstance(step, PickupObject):
        objects[step.obj] = replace(objects[step.obj], receptacle=None, location=None)
        held = step.obj
    elif isinstance(step, PutObject):
        objects[step.obj] = replace(objects[step.obj], receptacle=step.receptacle)
        receptacles[step.receptacle] = replace(receptacles[step.receptacle], full=True)
        held = None
    return replace(
        state,
        agent_location=location,
        receptacles=tuple(receptacles.values()),
        objects=tuple(objects.values()),
        held=held,
    )
