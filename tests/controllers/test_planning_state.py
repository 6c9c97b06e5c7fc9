"""The knowledge -> planning state translation, on the stand-in kitchen with every receptacle known."""

import pytest
from fake_kitchen import FakeKitchen

from hiprl.controllers.agents import EpisodeControllers
from hiprl.controllers.navigator import NavigationConfig
from hiprl.knowledge import Goal
from hiprl.ontology import can_contain
from hiprl.perception import GroundTruthDetector
from hiprl.planning import DOMAIN_PATH, FastDownwardPlanner, load_domain


class Episode:
    scene, seed, question, type, object, container = "FloorPlan1", 0, "How many mugs?", "counting", "Mug", None


@pytest.fixture(scope="module")
def run():
    sim = FakeKitchen("FloorPlan1")
    run = EpisodeControllers(sim, Episode(), GroundTruthDetector(), NavigationConfig(mode="gt"), FastDownwardPlanner(),
                   load_domain(DOMAIN_PATH), max_steps=100, planner_timeout=5.0, merge_iou=0.3,
                   replan_every_step=False, receptacles_known=True)
    run.observer.look()
    return run


def state_for(run, goal, prune=True):
    run.goal_writer.set(goal)
    run.planner.prune = prune
    return run.planner.planning_state()


def test_every_known_receptacle_is_placed_at_a_shared_location_with_distances(run):
    state, locations, receptacles_at = state_for(run, Goal("iqa_counting", "Mug"), prune=False)
    assert len(state.receptacles) == len(run.knowledge.view.receptacles())
    assert len(state.locations) == len(locations) <= len(state.receptacles) + 1
    assert sum(len(v) for v in receptacles_at.values()) == len(state.receptacles)
    assert all(state.distance(a, b) >= 0 for a in state.locations for b in state.locations)
    here = state.agent_location
    assert all(state.distance(here, r.location) > 0 or r.location == here for r in state.receptacles)


def test_pruning_keeps_what_the_goal_depends_on(run):
    counting, _, _ = state_for(run, Goal("iqa_counting", "Mug"))
    assert {r.receptacle_class for r in counting.receptacles} == {
        r.receptacle_class for r in run.knowledge.view.receptacles() if can_contain(r.receptacle_class, "Mug")}
    contains, _, _ = state_for(run, Goal("iqa_contains", "Mug", "Fridge"))
    assert {r.receptacle_class for r in contains.receptacles} == {"Fridge"}
    assert all(o.object_class == "Mug" for o in contains.objects)


def test_location_names_are_stable_across_calls(run):
    first, _, _ = state_for(run, Goal("vsp", "Mug", "Sink"))
    again, _, _ = state_for(run, Goal("vsp", "Mug", "Sink"))
    assert first.locations == again.locations and first.agent_location == again.agent_location
