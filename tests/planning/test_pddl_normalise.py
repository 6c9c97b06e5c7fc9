"""The Metric-FF dialect is normalised in one place; what cannot be read fails in one line."""

from __future__ import annotations

import pytest

from hiprl.planning import DOMAIN_PATH, PddlError, load_domain, normalise_domain, normalise_problem
from hiprl.planning.sexpr import parse

LOOSE_DOMAIN = """
; Metric-FF era: no requirements, functions before predicates, CamelCase, totalCost
(define (domain Tiny)
  (:functions (totalCost))
  (:predicates (At ?x) (Done))
  (:types thing object)
  (:action Finish
    :parameters (?t - thing)
    :precondition (and (At ?t) (not (Done)))
    :effect (and (Done) (increase (totalCost) 2))))
"""


def test_the_paper_domain_is_normalised_for_fast_downward():
    text = load_domain(DOMAIN_PATH)
    assert "(:requirements :adl :action-costs)" in text
    assert "totalcost" not in text and "(total-cost)" in text
    types = next(block for block in parse(text, "t")[2:] if block.head() == ":types")
    assert "object" not in [atom.text for atom in types[1:]]


def test_loose_domain_is_read():
    text = normalise_domain(LOOSE_DOMAIN)
    blocks = [block.head() for block in parse(text, "t")[2:]]
    assert blocks == [":requirements", ":types", ":predicates", ":functions", ":action"]
    requirements = next(b for b in parse(text, "t")[2:] if b.head() == ":requirements")
    assert {a.text for a in requirements[1:]} == {":typing", ":negative-preconditions", ":action-costs"}
    assert "(increase (total-cost) 2)" in text


def test_problem_gets_metric_and_cost_spelling():
    problem = (
        "(define (problem p) (:domain tiny) (:objects a - thing) (:init (At a) (= (totalCost) 0))"
        " (:goal (Done)))"
    )
    text = normalise_problem(problem)
    assert "(= (total-cost) 0)" in text and "(:metric minimize (total-cost))" in text


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "(define (domain d)\n  (:predicates (p))\n  (:action a :parameters () :effect (p))",
            r"mine\.pddl:1: '\(' is never closed",
        ),
        ("(define (domain d))\n)", r"mine\.pddl:2: unmatched '\)'"),
        (
            "(define (domain d)\n  (:durative-action move :parameters ()))",
            r"mine\.pddl:2: unsupported construct \(:durative-action ...\)",
        ),
        (
            "(define (domain d)\n  (:requirements :strips\n :durative-actions))",
            r"mine\.pddl:3: unsupported requirement ':durative-actions'",
        ),
        (
            "(define (domain d)\n (:action a\n  :parameters ()\n  :duration 3))",
            r"mine\.pddl:4: unsupported construct ':duration' in action a",
        ),
        ("(domain d)", r"mine\.pddl:1: expected '\(define \(domain NAME\) \.\.\.\)'"),
    ],
)
def test_unreadable_domain_fails_in_one_line(tmp_path, text, message):
    path = tmp_path / "mine.pddl"
    path.write_text(text)
    with pytest.raises(PddlError, match=message) as error:
        load_domain(path)
    assert "\n" not in str(error.value)


def test_problem_without_goal_fails_in_one_line():
    with pytest.raises(PddlError, match=r"<problem>:1: problem has no \(:goal \.\.\.\) section"):
        normalise_problem("(define (problem p) (:domain d) (:init))")


DUPLICATED_OBJECTS = """(define (problem twice) (:domain tiny)
  (:objects box - thing box shelf - thing spare)
  (:init (at box))
  (:goal (done)))"""


def test_an_object_declared_twice_is_declared_once_as_metric_ff_reads_it():
    text = normalise_problem(DUPLICATED_OBJECTS)
    assert "(:objects box - thing shelf - thing spare)" in text


def test_a_generated_problem_with_a_repeated_object_is_solved():
    from hiprl.planning import solve

    result = solve(LOOSE_DOMAIN, DUPLICATED_OBJECTS.replace("(done)", "(Done)"))
    assert result.solved and result.actions == ("(finish box)",), result.message


def test_an_object_declared_with_two_types_fails_in_one_line():
    with pytest.raises(PddlError, match="object box declared as both thing and place"):
        normalise_problem(DUPLICATED_OBJECTS.replace("box shelf - thing", "box - place shelf - thing"))
