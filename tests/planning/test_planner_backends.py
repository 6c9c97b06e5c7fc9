"""Every backend's plans are VALID (unified-planning's validator) from small to IQUAD-size kitchens,
and every way a planner can fail is a status, never an exception."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest
from conftest import validate

from hiprl.planning import (
    DOMAIN_PATH,
    EnhspPlanner,
    FastDownwardPlanner,
    ObjectState,
    PlanStatus,
    get_planner,
    solve,
    write_problem,
)
from hiprl.planning.examples import example_state

# The paper's example goal, verbatim from its appendix.
APPENDIX_GOAL = """(:goal
  (or
    (exists (?o - object)
      (objectType ?o MugType))
    (and
      (forall (?t - rtype)
        (forall (?r - receptacle)
          (or
            (not (and (canContain ?t MugType)
                      (receptacleType ?r ?t)))
            (checked ?r)
          )
        )
      )
      (forall (?re - receptacle)
        (not (opened ?re)))
    )
  )
)"""

GOALS = [
    ("iqa_counting", dict(object_type="Mug")),
    ("vsp", dict(object_type="Apple", receptacle_type="Fridge")),
    ("iqa_contains", dict(object_type="Bowl", receptacle_type="Cabinet")),
    ("iqa_existence", dict(object_type="Spoon")),
]


def kitchen_for(receptacles: int, goal: str, object_type: str, **_):
    """An example kitchen where the goal needs a plan: no object of the class known, except for
    VSP, where one lies on a table top so that it can be moved. IQUAD-size kitchens share opening
    positions as AI2-THOR's do (about 0.7 a receptacle)."""
    positions = round(0.7 * receptacles) if receptacles >= 30 else None
    state = example_state(receptacles, seed=receptacles, positions=positions)
    objects = tuple(o for o in state.objects if o.object_class != object_type)
    if goal == "vsp":
        table = next(r for r in state.receptacles if r.receptacle_class == "TableTop")
        objects += (ObjectState(f"{object_type}|9", object_type, receptacle=table.id),)
    return replace(state, objects=objects)


@pytest.mark.parametrize("receptacles, goal_index", [(5, 0), (15, 3), (30, 2), (45, 1)])
def test_fast_downward_plans_are_valid(domain_text, tmp_path, receptacles, goal_index):
    goal, bindings = GOALS[goal_index]
    problem = write_problem(kitchen_for(receptacles, goal, **bindings), goal, **bindings)
    result = solve(domain_text, problem, timeout=60)
    assert result.status is PlanStatus.SOLVED, result.message
    assert validate(domain_text, problem, result.actions, tmp_path) == result.cost


@pytest.mark.parametrize("receptacles, goal_index", [(5, 0), (8, 1), (10, 2)])
def test_backends_agree_on_validity_and_compare_costs(domain_text, tmp_path, receptacles, goal_index):
    goal, bindings = GOALS[goal_index]
    problem = write_problem(kitchen_for(receptacles, goal, **bindings), goal, **bindings)
    costs = {}
    for name in ("fast_downward", "enhsp"):
        result = solve(domain_text, problem, planner=name, timeout=60)
        assert result.status is PlanStatus.SOLVED, f"{name}: {result.message}"
        costs[name] = validate(domain_text, problem, result.actions, tmp_path / name)
        assert costs[name] == result.cost
    # Neither is optimal; both must at least be in the same range (a broken encoding would not be).
    assert max(costs.values()) <= 3 * min(costs.values()), costs


def test_appendix_domain_and_goal_verbatim_solve(tmp_path):
    domain_verbatim = DOMAIN_PATH.read_text()
    assert "(totalCost)" in domain_verbatim  # the Metric-FF dialect, untouched
    problem = write_problem(example_state(10, seed=4, known_objects=0), APPENDIX_GOAL)
    result = solve(domain_verbatim, problem, timeout=60)
    assert result.status is PlanStatus.SOLVED, result.message
    assert result.actions


def test_goal_already_true_is_an_empty_plan(domain_text):
    state = kitchen_for(6, "vsp", object_type="Apple")
    problem = write_problem(state, "iqa_existence", object_type="Apple")
    for name in ("fast_downward", "enhsp"):
        result = solve(domain_text, problem, planner=name, timeout=30)
        assert result.status is PlanStatus.GOAL_ALREADY_TRUE, f"{name}: {result.message}"
        assert result.actions == () and result.solved


@pytest.mark.parametrize("name", ["fast_downward", "enhsp"])
def test_unsolvable(domain_text, name):
    # VSP with no mug known: no plan can put one in the sink.
    problem = write_problem(
        example_state(8, seed=1, known_objects=0), "vsp", object_type="Mug", receptacle_type="Sink"
    )
    result = solve(domain_text, problem, planner=name, timeout=30)
    assert result.status is PlanStatus.UNSOLVABLE, result.message


@pytest.mark.parametrize("search", [FastDownwardPlanner().search, "astar(blind())"])
def test_timeout_within_limit_and_margin(domain_text, search):
    # Translating 45 receptacles alone outlasts 0.3 s; blind A* on 30 never finishes in 1.5 s.
    limit, receptacles = (0.3, 45) if search != "astar(blind())" else (1.5, 30)
    problem = write_problem(example_state(receptacles, seed=2), "iqa_counting", object_type="Mug")
    started = time.perf_counter()
    result = solve(domain_text, problem, timeout=limit, search=search)
    elapsed = time.perf_counter() - started
    assert result.status is PlanStatus.TIMEOUT, result.message
    assert elapsed < limit + 0.5


def test_malformed_problem_is_a_one_line_error(domain_text):
    result = solve(domain_text, "(define (problem p) (:domain qa_vsp_task)\n (:init (atLocation agent0 l)")
    assert result.status is PlanStatus.ERROR
    assert result.message == "<problem>:2: '(' is never closed"


def test_unknown_search_option_is_the_planners_own_message(domain_text):
    problem = write_problem(example_state(4, seed=1), "iqa_counting", object_type="Mug")
    result = solve(domain_text, problem, search="astar(blnd())")
    assert result.status is PlanStatus.ERROR
    assert "blnd" in result.message and "\n" not in result.message


def fake_binary(tmp_path, body: str) -> str:
    path = tmp_path / "planner.sh"
    path.write_text("#!/bin/sh\n" + body + "\n")
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    return str(path)


@pytest.mark.parametrize(
    "planner_factory, expected",
    [
        (lambda tmp: FastDownwardPlanner(binary=str(tmp / "missing")), "cannot start"),
        (lambda tmp: FastDownwardPlanner(binary=fake_binary(tmp, "kill -SEGV $$")), "exit -11"),
        (lambda tmp: EnhspPlanner(java=str(tmp / "no-java")), "cannot start"),
        (
            lambda tmp: EnhspPlanner(java=fake_binary(tmp, "echo 'Exception in thread main'; exit 1")),
            "Exception",
        ),
    ],
)
def test_missing_or_crashing_planner_is_an_error_status(domain_text, tmp_path, planner_factory, expected):
    problem = write_problem(example_state(4, seed=1), "iqa_counting", object_type="Mug")
    result = planner_factory(tmp_path).solve(domain_text, problem, timeout=30)
    assert result.status is PlanStatus.ERROR
    assert expected in result.message


def test_hung_planner_is_killed(domain_text, tmp_path):
    pid_file = tmp_path / "pid"
    binary = fake_binary(tmp_path, f"echo $$ > {pid_file}; sleep 60 & wait")
    problem = write_problem(example_state(4, seed=1), "iqa_counting", object_type="Mug")
    result = FastDownwardPlanner(binary=binary).solve(domain_text, problem, timeout=2.0)
    assert result.status is PlanStatus.TIMEOUT
    pid = int(pid_file.read_text())
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)


def test_unknown_planner_name_lists_the_valid_ones():
    with pytest.raises(ValueError, match=r"unknown planner 'metric_ff' \(valid: fast_downward, enhsp\)"):
        get_planner("metric_ff")
    with pytest.raises(ValueError, match="planner 'fast_downward'"):
        get_planner("fast_downward", serach="astar(blind())")


def test_translator_worker_ends_with_its_parent(tmp_path):
    """A parent killed outright leaves no translator worker behind, even while a process forked
    from it (as evaluation workers are) still holds the worker's request pipe open."""
    script = tmp_path / "parent.py"
    script.write_text(
        "import os, signal, time\n"
        "from hiprl.planning import FastDownwardPlanner\n"
        "planner = FastDownwardPlanner()\n"
        "sibling = os.fork()\n"
        "if sibling == 0:  # off the test's output pipe, which it would hold open\n"
        "    null = os.open(os.devnull, os.O_WRONLY)\n"
        "    os.dup2(null, 1)\n"
        "    os.dup2(null, 2)\n"
        "    time.sleep(60)\n"
        "    os._exit(0)\n"
        "print(planner._worker._process.pid, sibling, flush=True)\n"
        "os.kill(os.getpid(), signal.SIGKILL)\n"
    )
    killed = subprocess.run([sys.executable, str(script)], check=False, capture_output=True, text=True, timeout=60)
    worker, sibling = map(int, killed.stdout.split())
    try:
        deadline = time.monotonic() + 15
        while time.monotonic() < deadline and _alive(worker):
            time.sleep(0.2)
        assert not _alive(worker)
    finally:
        os.kill(sibling, signal.SIGKILL)


def _alive(pid: int) -> bool:
    """Running, or stopped: not gone and not a zombie (an orphan's end waits for init to reap it)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state != "Z"
