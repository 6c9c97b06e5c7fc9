"""EQA's goal through the default planner: look at the subject once known, else tour the doorways."""

from __future__ import annotations

import pytest
from test_goal_templates import house

from hiprl.ontology import EQA
from hiprl.planning import DOMAIN_PATH, get_planner, load_domain, write_problem


@pytest.fixture(scope="module")
def solve():
    planner, domain = get_planner("fast_downward"), load_domain(DOMAIN_PATH)
    yield lambda state: planner.solve(domain, write_problem(state, "eqa", vocabulary=EQA, subject_type="sofa"))
    planner.close()


def test_a_known_subject_is_looked_at_even_with_a_doorway_unseen_through(solve):
    assert solve(house(sofa=(), doorways=((),))).actions == ("(gotolocation agent0 here by_sofa)",)


def test_without_the_subject_the_next_doorway_is_looked_through(solve):
    assert solve(house(doorways=(("checked",), ()))).actions == ("(gotolocation agent0 here by_door2)",)


def test_nothing_is_left_once_the_subject_or_every_doorway_is_checked(solve):
    assert solve(house(doorways=(("checked",),))).solved and not solve(house(doorways=(("checked",),))).actions
    assert not solve(house(sofa=("checked",))).actions
