"""The knowledge -> planning state translation, on the stand-in kitchen with every receptacle known."""

import pytest
from fake_kitchen import FakeKitchen

from hiprl.controllers.agents import EpisodeControllers
from hiprl.controllers.navigator import NavigationConfig
from hiprl.controllers.planner import UNSEEN_PREFIX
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


def test_a_vsp_task_done_before_the_agent_acted_is_a_detection_error_and_planning_leaves_it_out():
    """VSP tasks never start done, so a mug believed in a sink that the agent did not put there
    (a false detection, or a wrong container) is not planned with: else the goal would hold at
    once. Once the agent has put a mug there itself, the mug counts."""
    sim = FakeKitchen("FloorPlan1")
    run = EpisodeControllers(sim, Episode(), GroundTruthDetector(), NavigationConfig(mode="gt"),
                             FastDownwardPlanner(), load_domain(DOMAIN_PATH), max_steps=100, planner_timeout=5.0,
                             merge_iou=0.3, replan_every_step=False, receptacles_known=True)
    view = run.knowledge.view
    sink = next(k for k in view.receptacles() if k.receptacle_class == "Sink")
    stray = run.observer.fusion.writer.add_object("Mug", sink.record.box, 0.5, None, sink.record_id)
    state, _, _ = state_for(run, Goal("vsp", "Mug", "Sink"))
    assert stray not in {o.id for o in state.objects}
    counting, _, _ = state_for(run, Goal("iqa_counting", "Mug"))  # other goals believe it as before
    assert stray in {o.id for o in counting.objects}
    run.planner.writer.pick_up(stray)
    run.planner.writer.put(sink.record_id)
    placed, _, _ = state_for(run, Goal("vsp", "Mug", "Sink"))
    assert (stray, sink.record_id) in {(o.id, o.receptacle) for o in placed.objects}


def test_the_search_for_an_unseen_vsp_object_never_assumes_it_in_the_target_receptacle(run):
    """search_unseen assumes an unseen object in each closed receptacle that can hold it, except
    those of the task's target class: the task never starts with the object there, and one
    assumed there would make the goal hold before anything was done."""
    state, _, _ = state_for(run, Goal("vsp", "Apple", "Fridge"))
    classes = {r.id: r.receptacle_class for r in state.receptacles}
    assumed = [o for o in state.objects if o.id.startswith(UNSEEN_PREFIX)]
    assert assumed and "Fridge" in classes.values()
    assert all(classes[o.receptacle] != "Fridge" for o in assumed)
    microwave, _, _ = state_for(run, Goal("vsp", "Apple", "Microwave"))
    classes = {r.id: r.receptacle_class for r in microwave.receptacles}
    assert "Fridge" in {classes[o.receptacle] for o in microwave.objects if o.id.startswith(UNSEEN_PREFIX)}
