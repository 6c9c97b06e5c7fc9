"""Goal relevance: the translator, given only what a goal can need, writes the same SAS task, and
the plans stay plans of the whole domain."""

from __future__ import annotations

from dataclasses import replace

import pytest
from conftest import validate
from test_translator_worker import KITCHEN, TASKS, kitchen_problem, rooms_problem, translate_afresh

from hiprl.planning import FastDownwardPlanner, PlanStatus, write_problem
from hiprl.planning.examples import example_state
from hiprl.planning.pddl import normalise_domain, normalise_problem
from hiprl.planning.relevance import relevant_domain
from hiprl.planning.sexpr import parse

# The rooms domain with a derived goal, a walk that also marks the way, and an action no goal needs.
DERIVED_DOMAIN = """(define (domain rooms-derived)
  (:requirements :adl :derived-predicates)
  (:types place item)
  (:predicates (at ?p - place) (in ?i - item ?p - place) (seen ?i - item) (linked ?p ?q - place)
               (empty ?p - place) (trodden ?p - place) (painted ?p - place) (all-seen))
  (:derived (all-seen) (forall (?i - item) (seen ?i)))
  (:action go
    :parameters (?from ?to - place)
    :precondition (and (at ?from) (linked ?from ?to))
    :effect (and (at ?to) (not (at ?from)) (trodden ?to)
                 (forall (?i - item) (when (in ?i ?to) (seen ?i)))))
  (:action paint
    :parameters (?p - place)
    :precondition (and (at ?p) (trodden ?p))
    :effect (painted ?p)))"""

# Fuel compared in a precondition: numbers this analysis does not follow.
NUMERIC_DOMAIN = """(define (domain fuel)
  (:requirements :strips :numeric-fluents)
  (:predicates (at ?p) (marked ?p))
  (:functions (fuel))
  (:action go :parameters (?a ?b) :precondition (and (at ?a) (>= (fuel) 1))
    :effect (and (at ?b) (not (at ?a)) (marked ?b) (decrease (fuel) 1))))"""


def derived_problem() -> str:
    problem = rooms_problem(5, 3).replace("(:domain rooms)", "(:domain rooms-derived)")
    return problem[: problem.index("(:goal")] + "(:goal (all-seen)))"


def action_names(domain: str) -> list[str]:
    return [block[1].text for block in parse(domain, "d")[2:] if block.head() == ":action"]


def test_an_iqa_goal_needs_neither_pickup_nor_put():
    problem = normalise_problem(kitchen_problem(10, "iqa_counting", 2, object_type="Mug"))
    relevant = relevant_domain(KITCHEN, problem)
    assert action_names(relevant.text) == ["gotolocation", "openobject", "closeobject"]
    assert relevant.irrelevant_predicates == {"inreceptacle", "holds", "holdsany", "full"}


def test_a_vsp_goal_keeps_every_action_but_checks_nothing():
    problem = normalise_problem(kitchen_problem(9, "vsp", 5, object_type="Apple", receptacle_type="Fridge"))
    relevant = relevant_domain(KITCHEN, problem)
    assert action_names(relevant.text) == action_names(KITCHEN)
    assert relevant.irrelevant_predicates == {"checked"}
    actions = relevant.text[relevant.text.index("(:action"):]
    assert "checked" not in actions and "forall (?r - receptacle)" not in actions.split("openobject")[0]


def test_a_derived_goal_makes_its_body_relevant():
    domain = normalise_domain(DERIVED_DOMAIN)
    relevant = relevant_domain(domain, normalise_problem(derived_problem()))
    assert action_names(relevant.text) == ["go"]
    assert relevant.irrelevant_predicates == {"trodden", "painted"}


def test_numeric_conditions_leave_the_domain_as_it_is():
    domain = normalise_domain(NUMERIC_DOMAIN)
    problem = "(define (problem p) (:domain fuel) (:objects a b) (:init (at a) (= (fuel) 3)) (:goal (at b)))"
    relevant = relevant_domain(domain, normalise_problem(problem))
    assert relevant.text == domain and not relevant.irrelevant_predicates


CASES = [*TASKS, ("rooms-derived", normalise_domain(DERIVED_DOMAIN), derived_problem()),
         ("kitchen-existence", KITCHEN, kitchen_problem(8, "iqa_existence", 4, object_type="Apple"))]


@pytest.mark.parametrize(("name", "domain", "problem"), CASES, ids=[case[0] for case in CASES])
def test_the_pruned_domain_translates_to_the_same_task(name, domain, problem, tmp_path):
    problem = normalise_problem(problem)
    pruned = relevant_domain(domain, problem).text
    assert translate_afresh(pruned, problem, tmp_path / "pruned") == translate_afresh(domain, problem, tmp_path / "whole")


@pytest.mark.parametrize(("goal", "bindings"), [("iqa_counting", {"object_type": "Mug"}),
                                                ("vsp", {"object_type": "Apple", "receptacle_type": "Fridge"})])
def test_plans_of_the_pruned_domain_are_the_plans_of_the_whole(goal, bindings, domain_text, tmp_path):
    problem = kitchen_problem(10, goal, 8, **bindings)
    results = {}
    for prune in (True, False):
        planner = FastDownwardPlanner(prune_irrelevant=prune)
        results[prune] = planner.solve(domain_text, problem)
        planner.close()
    assert results[True].status is PlanStatus.SOLVED
    assert (results[True].actions, results[True].cost) == (results[False].actions, results[False].cost)
    assert validate(domain_text, problem, results[True].actions, tmp_path) == results[True].cost


def test_a_goal_in_a_comment_is_not_the_goal():
    domain = normalise_domain(DERIVED_DOMAIN)
    problem = derived_problem().replace("(:goal", "; (:goal (painted p0))\n  (:goal")
    assert relevant_domain(domain, problem).irrelevant_predicates == {"trodden", "painted"}


@pytest.mark.parametrize("translator", ["worker", "process"])
def test_a_fact_no_action_left_reads_does_not_cost_a_translation(translator, domain_text):
    # An IQA goal needs no PutObject, and so no `full`: a receptacle found full asks the same task.
    state = example_state(8, seed=3)
    full = replace(state, receptacles=tuple(replace(r, full=i == 2) for i, r in enumerate(state.receptacles)))
    planner = FastDownwardPlanner(translator=translator)
    first = planner.solve(domain_text, write_problem(state, "iqa_counting", object_type="Mug"))
    again = planner.solve(domain_text, write_problem(full, "iqa_counting", object_type="Mug"))
    planner.close()
    assert first.status is PlanStatus.SOLVED and first.actions
    assert again.message == "the previous plan (same state)" and again.actions == first.actions
