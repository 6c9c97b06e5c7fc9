"""The planner in the loop: deterministic, its improved routes valid and never costlier, and any
PDDL domain still solved through the same interface."""

from __future__ import annotations

import subprocess
import sys

import pytest
from conftest import validate

from hiprl.planning import (
    FastDownwardPlanner,
    PlanStatus,
    build_problem,
    normalise_domain,
    normalise_problem,
    solve,
)
from hiprl.planning.backends.fast_downward import GREEDY_SEARCH
from hiprl.planning.examples import example_state
from hiprl.planning.improve import _TourSearch, improve_plan
from hiprl.planning.sas import SasTask

# Gripper (IPC 1998): balls carried between rooms; a domain whose route variable is the robot.
GRIPPER = """(define (domain gripper-strips)
  (:predicates (room ?r) (ball ?b) (gripper ?g) (at-robby ?r) (at ?b ?r) (free ?g) (carry ?o ?g))
  (:action move :parameters (?from ?to)
    :precondition (and (room ?from) (room ?to) (at-robby ?from))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick :parameters (?obj ?room ?gripper)
    :precondition (and (ball ?obj) (room ?room) (gripper ?gripper) (at ?obj ?room) (at-robby ?room) (free ?gripper))
    :effect (and (carry ?obj ?gripper) (not (at ?obj ?room)) (not (free ?gripper))))
  (:action drop :parameters (?obj ?room ?gripper)
    :precondition (and (ball ?obj) (room ?room) (gripper ?gripper) (carry ?obj ?gripper) (at-robby ?room))
    :effect (and (at ?obj ?room) (free ?gripper) (not (carry ?obj ?gripper)))))
"""


def gripper_problem(balls: int) -> str:
    names = " ".join(f"b{i}" for i in range(balls))
    facts = " ".join(f"(ball b{i}) (at b{i} rooma)" for i in range(balls))
    goal = " ".join(f"(at b{i} roomb)" for i in range(balls))
    return f"""(define (problem gripper-{balls}) (:domain gripper-strips)
  (:objects rooma roomb left right {names})
  (:init (room rooma) (room roomb) (gripper left) (gripper right) (free left) (free right)
         (at-robby rooma) {facts})
  (:goal (and {goal})))"""


def counting_problem(receptacles: int, seed: int) -> str:
    state = example_state(receptacles, seed=seed, positions=max(3, receptacles * 7 // 10))
    return build_problem(state, "iqa_counting", object_type="Mug").text


@pytest.mark.parametrize("receptacles, seed", [(12, 0), (20, 1)])
def test_improved_tours_are_valid_and_no_costlier_than_the_search_alone(
    domain_text, tmp_path, receptacles, seed
):
    problem = counting_problem(receptacles, seed)
    searched = FastDownwardPlanner(search=GREEDY_SEARCH, improve_checks=0).solve(domain_text, problem)
    improved = FastDownwardPlanner(search=GREEDY_SEARCH).solve(domain_text, problem)
    assert searched.solved and improved.solved, (searched.message, improved.message)
    assert validate(domain_text, problem, improved.actions, tmp_path) == improved.cost
    assert improved.cost < searched.cost  # a greedy tour of this many receptacles always has detours


def test_same_problem_same_plan_from_fresh_planners(domain_text):
    problem = counting_problem(20, seed=3)
    results = [FastDownwardPlanner().solve(domain_text, problem) for _ in range(2)]
    assert results[0].solved
    assert results[0].actions == results[1].actions and results[0].cost == results[1].cost


@pytest.mark.parametrize("receptacles, seed", [(14, 3), (30, 4)])
def test_improver_checks_candidates_from_checkpoints_as_whole_runs_would(domain_text, receptacles, seed,
                                                                         monkeypatch):
    """A candidate order is run only from where it leaves the current one to where it rejoins it
    in the same state: every answer must be the one running its whole plan gives."""
    answers = []
    partial = _TourSearch._valid

    def checked(search, order):
        answer = partial(search, order)
        answers.append((answer, search.task.plan_cost(search.plan(order), search.state) is not None))
        return answer

    monkeypatch.setattr(_TourSearch, "_valid", checked)
    assert FastDownwardPlanner(search=GREEDY_SEARCH).solve(domain_text, counting_problem(receptacles, seed)).solved
    assert all(answer == whole for answer, whole in answers)
    assert {answer for answer, _ in answers} == {True, False}  # both kinds of candidate were checked


def test_improver_on_another_domain_keeps_plans_valid():
    """Gripper's route variable (where the robot is) is found without knowing the domain."""
    result = solve(GRIPPER, gripper_problem(6), improve_checks=300)
    assert result.solved, result.message
    assert result.cost == 17  # the optimum: 6 picks, 6 drops, 5 moves (three trips with both hands full)


def test_improver_rejects_a_plan_that_is_not_one(tmp_path):
    result = solve(GRIPPER, gripper_problem(2), improve_checks=0)
    work = tmp_path / "sas"
    work.mkdir()
    (work / "d.pddl").write_text(normalise_domain(GRIPPER))
    (work / "p.pddl").write_text(normalise_problem(gripper_problem(2)))
    subprocess.run(
        [sys.executable, "-m", "fast_downward.translate", "d.pddl", "p.pddl", "--sas-file", "out.sas"],
        cwd=work,
        check=True,
        capture_output=True,
    )
    task = SasTask((work / "out.sas").read_text())
    assert improve_plan(task, result.actions)[1] == result.cost
    assert improve_plan(task, result.actions[1:]) is None  # first step missing: not a plan
    assert improve_plan(task, ("(move nowhere roomb)",)) is None  # no such operator


def test_a_time_limit_inside_the_search_is_refused():
    with pytest.raises(ValueError, match="max_time"):
        FastDownwardPlanner(search="lazy_greedy([ff()], max_time=1)")


def test_a_search_that_outlives_its_timeout_fails_without_a_partial_plan(domain_text):
    # An anytime search that writes plans and never ends on its own within the timeout.
    anytime = "let(h,ff(),iterated([lazy_greedy([h]),lazy_wastar([h],w=1)],repeat_last=true))"
    result = FastDownwardPlanner(search=anytime).solve(domain_text, counting_problem(40, seed=0), timeout=1.5)
    assert result.status is PlanStatus.TIMEOUT
    assert result.actions == ()


def test_solve_keeps_its_backend_warm_and_answers_the_same(domain_text):
    problem = counting_problem(12, seed=4)
    first, second = solve(domain_text, problem), solve(domain_text, problem)
    assert first.solved and first.actions == second.actions
    assert second.seconds < first.seconds  # the translation and plan were kept
