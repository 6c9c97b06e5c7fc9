"""`python -m hiprl.planning DOMAIN PROBLEM [--planner NAME] [--timeout S]`."""

from __future__ import annotations

import subprocess
import sys

from hiprl.planning import DOMAIN_PATH, write_problem
from hiprl.planning.examples import example_state


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "hiprl.planning", *args], capture_output=True, text=True, timeout=120
    )


def test_prints_the_plan_status_and_cost(tmp_path):
    problem = tmp_path / "problem.pddl"
    problem.write_text(write_problem(example_state(6, seed=1), "iqa_counting", object_type="Mug"))
    done = run_cli(str(DOMAIN_PATH), str(problem), "--timeout", "20")
    assert done.returncode == 0, done.stderr
    *actions, status, cost = done.stdout.strip().splitlines()
    assert actions and all(a.startswith("(") and a.endswith(")") for a in actions)
    assert status == "; status: solved"
    assert cost.startswith("; cost: ") and float(cost.split(": ")[1]) > 0


def test_goal_already_true_is_solved_with_an_empty_plan(tmp_path):
    state = example_state(4, seed=1)
    problem = tmp_path / "problem.pddl"
    problem.write_text(write_problem(state, "iqa_existence", object_type=state.objects[0].object_class))
    done = run_cli(str(DOMAIN_PATH), str(problem), "--planner", "enhsp")
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == ["; status: solved", "; cost: 0"]


def test_unsolvable_exits_nonzero(tmp_path):
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        write_problem(
            example_state(4, seed=1, known_objects=0), "vsp", object_type="Mug", receptacle_type="Sink"
        )
    )
    done = run_cli(str(DOMAIN_PATH), str(problem))
    assert done.returncode == 1
    assert "; status: unsolvable" in done.stdout


def test_bad_input_is_one_line_on_stderr(tmp_path):
    problem = tmp_path / "broken.pddl"
    problem.write_text("(define (problem p)\n (:domain qa_vsp_task)\n (:init (atlocation agent0 l)\n")
    done = run_cli(str(DOMAIN_PATH), str(problem))
    assert done.returncode == 1
    assert "; status: error" in done.stdout
    assert done.stderr.strip() == f"{problem}:3: '(' is never closed"
    missing = run_cli(str(DOMAIN_PATH), str(tmp_path / "nope.pddl"))
    assert missing.returncode == 1 and "nope.pddl: cannot read file" in missing.stderr
    unknown = run_cli(str(DOMAIN_PATH), str(problem), "--planner", "metric_ff")
    assert unknown.returncode == 2 and "invalid choice: 'metric_ff'" in unknown.stderr
