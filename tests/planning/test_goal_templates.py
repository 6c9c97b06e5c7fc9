"""Each goal template means what its question needs, judged by unified-planning on hand-made states."""

from __future__ import annotations

import pytest
from conftest import goal_holds

from hiprl.ontology import EQA
from hiprl.planning import (
    GoalTemplate,
    ObjectState,
    PddlError,
    PlanningState,
    ReceptacleState,
    available_goals,
    load_goal,
    write_problem,
)

LOCATIONS = ("here", "by_fridge", "by_cabinet", "by_table", "by_sink")


def kitchen(*, fridge=(), cabinet=(), table=(), objects=(), held=None) -> PlanningState:
    """A fridge, a cabinet, a table top and a sink; flags like "checked"/"opened" set per receptacle."""

    def receptacle(rid, cls, loc, flags):
        return ReceptacleState(rid, cls, loc, opened="opened" in flags, checked="checked" in flags)

    receptacles = (
        receptacle("Fridge|1", "Fridge", "by_fridge", fridge),
        receptacle("Cabinet|+00.68|+02.02|-02.46", "Cabinet", "by_cabinet", cabinet),
        receptacle("CounterTop|1", "TableTop", "by_table", table),
        receptacle("Sink|1", "Sink", "by_sink", ("checked",)),
    )
    distances = {(a, b): 3 + i + j for i, a in enumerate(LOCATIONS) for j, b in enumerate(LOCATIONS) if i < j}
    return PlanningState("here", LOCATIONS, distances, receptacles, tuple(objects), held)


def mug_in(receptacle_id: str) -> ObjectState:
    return ObjectState("Mug|1", "Mug", receptacle=receptacle_id)


ALL_CHECKED = dict(fridge=("checked",), cabinet=("checked",), table=("checked",))


def holds(domain_text, tmp_path, goal, state, **bindings) -> bool:
    return goal_holds(domain_text, write_problem(state, goal, **bindings), tmp_path)


def test_the_five_templates_ship():
    assert set(available_goals()) >= {"iqa_existence", "iqa_counting", "iqa_contains", "vsp", "eqa"}
    for name in ("iqa_existence", "iqa_counting"):
        assert load_goal(name).placeholders == {"object_type"}
    for name in ("iqa_contains", "vsp"):
        assert load_goal(name).placeholders == {"object_type", "receptacle_type"}


def test_existence(domain_text, tmp_path):
    goal = load_goal("iqa_existence")
    assert holds(domain_text, tmp_path, goal, kitchen(objects=[mug_in("CounterTop|1")]), object_type="Mug")
    # A mug-capable receptacle unchecked: not yet.
    assert not holds(
        domain_text, tmp_path, goal, kitchen(fridge=("checked",), table=("checked",)), object_type="Mug"
    )
    assert holds(domain_text, tmp_path, goal, kitchen(**ALL_CHECKED), object_type="Mug")
    # Everything checked but the fridge left open: not yet.
    open_fridge = dict(ALL_CHECKED, fridge=("checked", "opened"))
    assert not holds(domain_text, tmp_path, goal, kitchen(**open_fridge), object_type="Mug")
    # Bread cannot be in a cabinet: the unchecked cabinet does not matter.
    assert holds(
        domain_text, tmp_path, goal, kitchen(fridge=("checked",), table=("checked",)), object_type="Bread"
    )


def test_counting_needs_every_capable_receptacle_checked(domain_text, tmp_path):
    goal = load_goal("iqa_counting")
    mug_known = [mug_in("CounterTop|1")]
    assert not holds(
        domain_text, tmp_path, goal, kitchen(table=("checked",), objects=mug_known), object_type="Mug"
    )
    assert not holds(domain_text, tmp_path, goal, kitchen(**dict(ALL_CHECKED, cabinet=())), object_type="Mug")
    assert holds(domain_text, tmp_path, goal, kitchen(**ALL_CHECKED, objects=mug_known), object_type="Mug")
    assert not holds(
        domain_text,
        tmp_path,
        goal,
        kitchen(**dict(ALL_CHECKED, cabinet=("checked", "opened"))),
        object_type="Mug",
    )


def test_contains_looks_only_at_the_named_class(domain_text, tmp_path):
    goal = load_goal("iqa_contains")
    bind = dict(object_type="Mug", receptacle_type="Fridge")
    assert not holds(domain_text, tmp_path, goal, kitchen(cabinet=("checked",), table=("checked",)), **bind)
    assert holds(domain_text, tmp_path, goal, kitchen(fridge=("checked",)), **bind)  # cabinet unchecked
    assert holds(domain_text, tmp_path, goal, kitchen(objects=[mug_in("Fridge|1")]), **bind)
    # A mug elsewhere answers nothing about the fridge.
    assert not holds(domain_text, tmp_path, goal, kitchen(objects=[mug_in("CounterTop|1")]), **bind)


def test_vsp_needs_the_object_in_the_target_with_everything_closed(domain_text, tmp_path):
    goal = load_goal("vsp")
    bind = dict(object_type="Mug", receptacle_type="Sink")
    assert holds(domain_text, tmp_path, goal, kitchen(objects=[mug_in("Sink|1")]), **bind)
    assert not holds(domain_text, tmp_path, goal, kitchen(objects=[mug_in("CounterTop|1")]), **bind)
    assert not holds(
        domain_text, tmp_path, goal, kitchen(fridge=("opened",), objects=[mug_in("Sink|1")]), **bind
    )
    held = kitchen(objects=[ObjectState("Mug|1", "Mug", receptacle=None)], held="Mug|1")
    assert not holds(domain_text, tmp_path, goal, held, **bind)


def test_unknown_placeholder_names_the_file(tmp_path):
    path = tmp_path / "mine.pddl"
    path.write_text(";; my goal\n(:goal (exists (?o - object) (objectType ?o {objct_type})))\n")
    with pytest.raises(PddlError, match=r"mine\.pddl:2: unknown placeholder \{objct_type\}"):
        load_goal(path)


def test_syntax_error_names_the_file_and_line(tmp_path):
    path = tmp_path / "broken.pddl"
    path.write_text("(:goal\n  (and (checked ?r)\n")
    with pytest.raises(PddlError, match=r"broken\.pddl:2: '\(' is never closed") as error:
        load_goal(path)
    assert "\n" not in str(error.value)


def test_bindings_are_checked():
    goal = load_goal("vsp")
    with pytest.raises(ValueError, match="goal needs receptacle_type"):
        goal.render(object_type="Mug")
    with pytest.raises(ValueError, match="'Teapot' is not one of"):
        goal.render(object_type="Teapot", receptacle_type="Sink")
    with pytest.raises(ValueError, match="unknown goal template 'vps'"):
        load_goal("vps")


def test_render_substitutes_the_class_constant():
    text = GoalTemplate.from_text("(:goal (objectType o1 {object_type}))").render(object_type="Mug")
    assert text == "(:goal (objectType o1 mugtype))"


def house(*, sofa=None, doorways=()) -> PlanningState:
    """A house's landmarks: a table, maybe a sofa (its flags), and doorways (their flags)."""
    receptacles = [ReceptacleState("table|1", "table", "by_table", checked=True)]
    if sofa is not None:
        receptacles.append(ReceptacleState("sofa|1", "sofa", "by_sofa", checked="checked" in sofa))
    receptacles += [ReceptacleState(f"doorway|{i}", "doorway", f"by_door{i}", checked="checked" in flags)
                    for i, flags in enumerate(doorways, start=1)]
    locations = ("here", "by_table", "by_sofa", *(f"by_door{i}" for i in range(1, len(doorways) + 1)))
    locations = tuple(loc for loc in locations if loc != "by_sofa" or sofa is not None)
    distances = {(a, b): 2 + i + j for i, a in enumerate(locations) for j, b in enumerate(locations) if i < j}
    return PlanningState("here", locations, distances, tuple(receptacles))


def test_eqa_looks_at_the_subject_or_through_every_doorway_seen(domain_text, tmp_path):
    goal, bind = load_goal("eqa"), {"vocabulary": EQA, "subject_type": "sofa"}
    assert goal.placeholders == {"subject_type"}
    assert holds(domain_text, tmp_path, goal, house(sofa=("checked",), doorways=((),)), **bind)
    assert not holds(domain_text, tmp_path, goal, house(sofa=(), doorways=((),)), **bind)
    # A subject known: looking through the doorways no longer does ("if it knows where it is").
    assert not holds(domain_text, tmp_path, goal, house(sofa=(), doorways=(("checked",),)), **bind)
    # The subject not found: done only once every doorway seen was looked through.
    assert not holds(domain_text, tmp_path, goal, house(doorways=(("checked",), ())), **bind)
    assert holds(domain_text, tmp_path, goal, house(doorways=(("checked",), ("checked",))), **bind)


def test_eqa_classes_are_typed_in_eqas_vocabulary():
    text = write_problem(house(sofa=()), "eqa", vocabulary=EQA, subject_type="sofa")
    assert "sofatype" in text and "doorwaytype" in text and "mugtype" not in text
    with pytest.raises(ValueError, match="is not a receptacle class of IQUAD"):
        write_problem(house(sofa=()), "eqa", subject_type="Fridge")  # IQUAD's vocabulary: no sofa
    with pytest.raises(ValueError, match="subject_type='Mug' is not one of"):
        write_problem(house(sofa=()), "eqa", vocabulary=EQA, subject_type="Mug")
