"""The problem writer: legal names for simulator ids, and back; only the locations that matter."""

from __future__ import annotations

import re

import pytest

from hiprl.planning import (
    GotoLocation,
    ObjectState,
    OpenObject,
    PlanningState,
    ReceptacleState,
    build_problem,
    write_problem,
)
from hiprl.planning.examples import example_state
from hiprl.planning.sexpr import parse

CABINET = "Cabinet|+00.68|+02.02|-02.46"
OTHER_CABINET = "Cabinet|-00.68|+02.02|-02.46"


def two_cabinets(**changes) -> PlanningState:
    fields = dict(
        agent_location="start",
        locations=("start", "a", "b", "unused"),
        distances={
            ("start", "a"): 4,
            ("a", "b"): 2,
            ("start", "b"): 5,
            ("start", "unused"): 9,
            ("a", "unused"): 9,
            ("b", "unused"): 9,
        },
        receptacles=(
            ReceptacleState(CABINET, "Cabinet", "a"),
            ReceptacleState(OTHER_CABINET, "Cabinet", "b"),
        ),
        objects=(ObjectState("Mug|1", "Mug", receptacle=None),),
        held="Mug|1",
    )
    fields.update(changes)
    return PlanningState(**fields)


def test_ids_get_legal_distinct_names_and_resolve_back():
    problem = build_problem(two_cabinets(), "iqa_existence", object_type="Mug")
    names = problem.names.to_pddl
    assert names[CABINET] == "cabinet_p00_68_p02_02_m02_46"
    assert names[CABINET] != names[OTHER_CABINET]
    assert all(re.fullmatch(r"[a-z][a-z0-9_]*", name) for name in names.values())
    assert names["start"] != "start"  # a word PDDL+ grammars reserve
    step = OpenObject("agent0", names["a"], names[CABINET])
    assert problem.resolve(step) == OpenObject("agent0", "a", CABINET)
    parse(problem.text, "problem")  # well-formed


def test_only_relevant_locations_are_written():
    text = write_problem(two_cabinets(), "iqa_existence", object_type="Mug")
    assert "unused" not in text
    assert "(= (distance a b) 2)" in text and "(= (distance b a) 2)" in text
    assert "(holds agent0 mug_1)" in text and "(holdsany agent0)" in text


def test_missing_distance_is_one_clear_error():
    state = two_cabinets(distances={("start", "a"): 4})
    with pytest.raises(ValueError, match="no distance between locations 'start' and 'b'"):
        write_problem(state, "iqa_existence", object_type="Mug")


@pytest.mark.parametrize(
    "change, message",
    [
        (dict(agent_location="nowhere"), "agent location 'nowhere'"),
        (dict(held=None), "object 'Mug|1' is in no receptacle but the agent does not hold it"),
        (
            dict(receptacles=(ReceptacleState("X|1", "Cupboard", "a"),)),
            "class 'Cupboard' is not a receptacle class of IQUAD",
        ),
    ],
)
def test_inconsistent_state_is_one_clear_error(change, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        write_problem(two_cabinets(**change), "iqa_existence", object_type="Mug")


def test_plan_steps_are_typed(domain_text):
    from hiprl.planning import solve

    problem = build_problem(example_state(6, seed=3), "iqa_counting", object_type="Mug")
    result = solve(domain_text, problem.text, timeout=30)
    assert result.status == "solved"
    assert len(result.plan) == len(result.actions)
    assert isinstance(result.plan[0], GotoLocation)
    assert result.plan[0].to_pddl() == result.actions[0]
    assert problem.resolve(result.plan[0]).start == "start"
