"""Reusing the translation and the plan between replans never changes what a plan means:
every plan returned while replanning is VALID for the problem of that moment."""

from __future__ import annotations

from dataclasses import replace

from conftest import validate

from hiprl.planning import FastDownwardPlanner, ObjectState, PlanStatus, build_problem
from hiprl.planning.examples import example_state, execute


def test_replanning_along_the_plan_stays_valid(domain_text, tmp_path):
    state = example_state(8, seed=5)
    table = next(r for r in state.receptacles if r.receptacle_class == "TableTop")
    state = replace(state, objects=(ObjectState("Apple|1", "Apple", receptacle=table.id),))
    goal = ("vsp", dict(object_type="Apple", receptacle_type="Fridge"))
    planner = FastDownwardPlanner()
    reused, planned = 0, 0
    for step in range(8):
        problem = build_problem(state, goal[0], **goal[1])
        result = planner.solve(domain_text, problem.text)
        assert result.solved, result.message
        reused += "previous plan" in result.message
        if not result.actions:
            break
        planned += 1
        assert validate(domain_text, problem.text, result.actions, tmp_path / str(step)) == result.cost
        state = execute(state, problem.resolve(result.plan[0]))
    planner.close()
    # Some calls were answered with the rest of an earlier plan; the last, where the goal held,
    # with no planner at all.
    assert planned >= 4 and reused >= 2
    assert result.status is PlanStatus.GOAL_ALREADY_TRUE and "initial state" in result.message

def test_a_state_the_translation_cannot_express_is_translated_afresh(domain_text, tmp_path):
    base = example_state(8, seed=6)
    tables = [r for r in base.receptacles if not r.is_openable]
    checked = replace(base, receptacles=tuple(replace(r, checked=r in tables) for r in base.receptacles))
    # `checked` is never deleted: translated from a state where a table top is checked, the
    # translator fixes it as a constant; the state where it is not must not reuse that task.
    unchecked = replace(base, receptacles=tuple(replace(r, checked=False) for r in base.receptacles))
    cabinets = [r for r in base.receptacles if r.receptacle_class == "Cabinet"][:2]
    # Two receptacles open at once: outside what OpenObject's precondition lets the domain reach.
    two_open = replace(
        base,
        receptacles=tuple(replace(r, opened=r in cabinets, checked=r in cabinets) for r in base.receptacles),
    )
    planner = FastDownwardPlanner()
    for index, state in enumerate([checked, unchecked, two_open, checked]):
        problem = build_problem(state, "iqa_counting", object_type="Mug")
        result = planner.solve(domain_text, problem.text)
        assert result.status is PlanStatus.SOLVED, result.message
        assert validate(domain_text, problem.text, result.actions, tmp_path / str(index)) == result.cost
    planner.close()

def test_goal_already_true_then_not_is_not_served_from_a_trivial_translation(domain_text):
    state = example_state(6, seed=7)
    done = replace(state, receptacles=tuple(replace(r, checked=True) for r in state.receptacles))
    planner = FastDownwardPlanner()
    assert (
        planner.solve(domain_text, build_problem(done, "iqa_counting", object_type="Mug").text).status
        is PlanStatus.GOAL_ALREADY_TRUE
    )
    result = planner.solve(domain_text, build_problem(state, "iqa_counting", object_type="Mug").text)
    assert result.status is PlanStatus.SOLVED and result.actions
    planner.close()
