"""The translator worker's faster grounding gives the translator's own output, byte for byte.

The worker (hiprl/planning/backends/translator_worker.py) grounds quantified conditional effects
from the facts that can match them, once per binding of the variables they read. Each task here
is translated by one long-lived worker, in turn, and by a fresh `fast_downward.translate`
process, and the two SAS files must be the same: the kitchen domain's walks, an effect reading
two of its action's variables, one with no atom to bind it from, and the same problem again after
others (nothing a translation keeps may leak into the next).
"""

from __future__ import annotations

import itertools
import subprocess
import sys
from dataclasses import replace

import pytest

from hiprl.planning import DOMAIN_PATH, ObjectState, write_problem
from hiprl.planning.backends.fast_downward import _TranslatorWorker
from hiprl.planning.examples import example_state
from hiprl.planning.pddl import normalise_domain, normalise_problem

# Walking from a lit place sees the items at the destination; walking anywhere lights the places
# linked to the destination that hold no item (no atom of that condition binds its parameter).
ROOMS_DOMAIN = """(define (domain rooms)
  (:requirements :adl)
  (:types place item)
  (:predicates (at ?p - place) (in ?i - item ?p - place) (seen ?i - item) (lit ?p - place)
               (linked ?p ?q - place) (empty ?p - place))
  (:action go
    :parameters (?from ?to - place)
    :precondition (and (at ?from) (linked ?from ?to))
    :effect (and (at ?to) (not (at ?from))
                 (forall (?i - item) (when (and (in ?i ?to) (lit ?from)) (seen ?i)))
                 (forall (?q - place) (when (and (not (lit ?q)) (empty ?q)) (lit ?q)))))
  (:action light
    :parameters (?p - place)
    :precondition (at ?p)
    :effect (lit ?p)))"""


def rooms_problem(places: int, items: int) -> str:
    names = [f"p{i}" for i in range(places)]
    links = " ".join(f"(linked {a} {b}) (linked {b} {a})" for a, b in itertools.pairwise(names))
    held = {f"i{i}": names[(3 * i + 1) % places] for i in range(items)}
    empty = " ".join(f"(empty {p})" for p in names if p not in held.values())
    contents = " ".join(f"(in {item} {place})" for item, place in held.items())
    goal = " ".join(f"(seen {item})" for item in list(held)[::2])
    return (f"(define (problem rooms{places}) (:domain rooms)\n"
            f"  (:objects {' '.join(names)} - place {' '.join(held)} - item)\n"
            f"  (:init (at p0) {links} {contents} {empty})\n"
            f"  (:goal (and {goal})))")


def kitchen_problem(receptacles: int, goal: str, seed: int, **bindings: str) -> str:
    """An example kitchen with receptacles sharing positions and one of them open; for VSP, the
    task's object on a table top."""
    state = example_state(receptacles, seed=seed, positions=round(0.7 * receptacles))
    opened = tuple(replace(r, opened=True) if i == 1 and r.is_openable else r for i, r in enumerate(state.receptacles))
    objects = state.objects
    if goal == "vsp":
        table = next(r for r in state.receptacles if r.receptacle_class == "TableTop")
        objects += (ObjectState("Apple|1", bindings["object_type"], receptacle=table.id),)
    return write_problem(replace(state, receptacles=opened, objects=objects), goal, **bindings)


KITCHEN = normalise_domain(DOMAIN_PATH.read_text())
TASKS = [
    ("kitchen-counting", KITCHEN, kitchen_problem(12, "iqa_counting", 3, object_type="Mug")),
    ("kitchen-vsp", KITCHEN, kitchen_problem(9, "vsp", 5, object_type="Apple", receptacle_type="Fridge")),
    ("kitchen-contains", KITCHEN, kitchen_problem(7, "iqa_contains", 1, object_type="Bowl",
                                                  receptacle_type="Cabinet")),
    ("rooms", ROOMS_DOMAIN, rooms_problem(6, 5)),
    ("rooms-larger", ROOMS_DOMAIN, rooms_problem(9, 7)),
]


def translate_afresh(domain: str, problem: str, folder) -> str:
    folder.mkdir(parents=True)
    (folder / "domain.pddl").write_text(domain)
    (folder / "problem.pddl").write_text(problem)
    subprocess.run([sys.executable, "-m", "fast_downward.translate", "domain.pddl", "problem.pddl",
                    "--sas-file", "output.sas"], cwd=folder, check=True, capture_output=True, timeout=120)
    return (folder / "output.sas").read_text()


@pytest.fixture(scope="module")
def worker():
    worker = _TranslatorWorker(memory_limit_mb=None)
    yield worker
    worker.stop()


def test_worker_translations_are_the_translators_own(worker, tmp_path):
    # Each task, then the first one again: a translation must not see what the last one kept.
    for position, (name, domain, problem) in enumerate([*TASKS, TASKS[0]]):
        folder = tmp_path / f"{position}-{name}"
        expected = translate_afresh(domain, normalise_problem(problem), folder / "afresh")
        (folder / "domain.pddl").write_text(domain)
        (folder / "problem.pddl").write_text(normalise_problem(problem))
        outcome = worker.translate({"domain": str(folder / "domain.pddl"), "problem": str(folder / "problem.pddl"),
                                    "sas": str(folder / "output.sas"), "options": []}, timeout=120)
        assert outcome.returncode == 0, outcome.output
        assert (folder / "output.sas").read_text() == expected, name
        assert "begin_operator" in expected  # a task with something to ground
