"""A goal that already holds is answered without a planner, exactly when the empty plan is valid."""

from __future__ import annotations

import sys
from dataclasses import replace

import pytest
from conftest import goal_holds

from hiprl.planning import Planner, PlanResult, PlanStatus, build_problem, normalise_domain, normalise_problem
from hiprl.planning.backends.base import run_process
from hiprl.planning.examples import example_state
from hiprl.planning.goal_check import goal_holds_initially

TEMPLATES = ("iqa_existence", "iqa_counting", "iqa_contains", "vsp")


def kitchen_cases(seed: int):
    """A kitchen as found (some receptacle open) and with everything checked and closed, asked
    about the class of an object it holds, in the class of receptacle holding it, and about
    a class it does not hold."""
    state = example_state(8, seed=seed)
    done = replace(state, receptacles=tuple(replace(r, checked=True, opened=False) for r in state.receptacles))
    held = next(o for o in state.objects if o.receptacle is not None)
    holder = next(r.receptacle_class for r in state.receptacles if r.id == held.receptacle)
    absent = next(c for c in ("Mug", "Apple", "Egg", "Bread") if all(o.object_class != c for o in state.objects))
    for kitchen in (state, done):
        for object_type in (held.object_class, absent):
            yield kitchen, {"object_type": object_type, "receptacle_type": holder}


@pytest.mark.parametrize("template", TEMPLATES)
def test_agrees_with_an_independent_simulator_on_kitchen_goals(domain_text, tmp_path, template):
    domain = normalise_domain(domain_text)
    verdicts = []
    cases = [case for seed in (0, 3) for case in kitchen_cases(seed)]
    for index, (state, bindings) in enumerate(cases):
        if template != "vsp" and template != "iqa_contains":
            bindings = {"object_type": bindings["object_type"]}
        problem = normalise_problem(build_problem(state, template, **bindings).text)
        verdict = goal_holds_initially(domain, problem)
        assert verdict == goal_holds(domain, problem, tmp_path / str(index))
        verdicts.append(verdict)
    assert True in verdicts and False in verdicts


DOMAIN = """(define (domain shapes) (:requirements :adl :derived-predicates)
  (:types block ball - thing thing)
  (:constants table - thing)
  (:predicates (on ?x - thing ?y - thing) (red ?x - thing) (clear ?x - thing))
  (:derived (clear ?x - thing) (not (exists (?y - thing) (on ?y ?x))))
  (:action paint :parameters (?x - thing) :precondition (not (red ?x)) :effect (red ?x)))"""


def problem(goal: str, init: str = "(on b1 table) (red b1) (red r1)") -> str:
    return normalise_problem(f"""(define (problem p) (:domain shapes)
      (:objects b1 b2 - block r1 - ball)
      (:init {init})
      (:goal {goal}))""")


@pytest.mark.parametrize("goal, expected", [
    ("(on b1 table)", True),
    ("(on b2 table)", False),
    ("(forall (?b - block) (red ?b))", False),  # b2 is not red: closed world
    ("(forall (?b - ball) (red ?b))", True),
    ("(exists (?t - thing) (and (on ?t table) (red ?t)))", True),  # blocks are things
    ("(forall (?t - thing) (imply (on ?t table) (red ?t)))", True),
    ("(exists (?x - thing) (= ?x table))", True),  # constants are objects of their type
    ("(or (not (red r1)) (and (red b1) (not (on r1 b1))))", True),
])
def test_reads_adl_goals_under_the_closed_world(goal, expected):
    assert goal_holds_initially(normalise_domain(DOMAIN), problem(goal)) is expected


@pytest.mark.parametrize("goal", [
    "(clear b2)",  # derived: the axioms decide it
    "(forall (?b - block) (clear ?b))",
    "(heavy b1)",  # not a declared predicate: the planner reports it
    "(forall (?x - sphere) (red ?x))",  # not a declared type
    "(red ?free)",
])
def test_leaves_to_the_planner_what_the_initial_state_alone_does_not_settle(goal):
    assert goal_holds_initially(normalise_domain(DOMAIN), problem(goal)) is None


class CountingPlanner(Planner):
    name = "counting"

    def __init__(self):
        super().__init__()
        self.calls = 0

    def _solve(self, domain, problem, timeout):
        self.calls += 1
        return PlanResult(PlanStatus.SOLVED, actions=("(paint b2)",), cost=1)


def test_no_planner_runs_for_a_goal_that_holds():
    planner = CountingPlanner()
    held = planner.solve(DOMAIN, problem("(red b1)"))
    assert held.status is PlanStatus.GOAL_ALREADY_TRUE and held.actions == () and planner.calls == 0
    assert planner.solve(DOMAIN, problem("(red b2)")).status is PlanStatus.SOLVED and planner.calls == 1
    assert planner.solve(DOMAIN, problem("(clear b2)")).status is PlanStatus.SOLVED and planner.calls == 2


def test_a_planner_process_runs_under_its_memory_limit():
    outcome = run_process([sys.executable, "-c", "bytearray(1 << 30)"], timeout=30, memory_limit_mb=512)
    assert outcome.returncode != 0 and "MemoryError" in outcome.output
    assert run_process([sys.executable, "-c", "bytearray(1 << 28)"], timeout=30,
                       memory_limit_mb=1024).returncode == 0
