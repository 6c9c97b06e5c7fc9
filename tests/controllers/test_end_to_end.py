"""Whole episodes in a real kitchen (FloorPlan14: 14 receptacles) with GT perception. Each test
picks the first spawn seed whose room fits it (only mug in a closed cabinet, no bowl, ...)."""

from dataclasses import replace

import pytest

from hiprl.controllers import NavigationConfig, OracleAgent, PlannerOnlyAgent
from hiprl.ontology import can_contain
from hiprl.perception import GroundTruthDetector
from hiprl.planning import FastDownwardPlanner
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.sim.layout import load_layout
from hiprl.sim.spawn import spawn_objects
from hiprl.sim.types import INTERACTION_ACTIONS
from hiprl.tasks import IQAEpisode, VSPEpisode, iqa_answer, vsp_success

SCENE = "FloorPlan14"
# Greedy search, run to its first plan: the default planner's anytime budget buys shorter plans
# at seconds a call, which these tests of behaviour do not need.
FAST = FastDownwardPlanner(search="lazy_greedy([ff()], preferred=[ff()])")
LAYOUT = load_layout(SCENE)
CLASS = {r.object_id: r.iquad_type for r in LAYOUT.receptacles}


def seed_where(fits) -> int:
    """The first spawn seed whose objects (class, IQUAD class of the receptacle) fit."""
    for seed in range(500):
        if fits([(o.object_type, CLASS[o.parent]) for o in spawn_objects(LAYOUT, seed)]):
            return seed
    raise AssertionError("no seed fits")


def question(fits, text, kind, obj, container=None):
    return IQAEpisode(SCENE, seed_where(fits), text, kind, obj, container, None)


MUG = question(lambda objs: [r for o, r in objs if o == "Mug"] == ["Cabinet"],
               "Is there a mug in the room?", "existence", "Mug")
BOWL = question(lambda objs: all(o != "Bowl" for o, _ in objs), "Is there a bowl in the room?", "existence", "Bowl")
# Not in the sink: some sink slots cannot be seen from the sink's opening pose (FloorPlan14,
# seed 0), so no agent could count an object there by looking.
POTATOES = question(lambda objs: sum(o == "Potato" for o, _ in objs) >= 2 and ("Potato", "Sink") not in objs,
                    "How many potatoes are in the room?", "counting", "Potato")
MICROWAVE = next(r for r in LAYOUT.receptacles if r.iquad_type == "Microwave")
POTATO_TO_MICROWAVE = VSPEpisode(SCENE, seed_where(
    lambda objs: any(o == "Potato" and r != "Microwave" for o, r in objs)
    and sum(r == "Microwave" for _, r in objs) < MICROWAVE.capacity),
    "Put a potato in the microwave.", "Potato", "Microwave")


@pytest.fixture(scope="module")
def sim():
    simulator = KitchenSimulator(SCENE, width=96, height=96)
    yield simulator
    simulator.close()


@pytest.fixture(scope="module")
def oracle():
    return OracleAgent(planner=FAST)


def truth(sim, episode):
    sim.reset(seed=episode.seed)
    return iqa_answer(episode, sim.metadata())


def test_the_mug_hidden_in_a_closed_cabinet_is_found(sim, oracle):
    assert truth(sim, MUG) is True
    cabinet = next(o.parent for o in sim.metadata().objects if o.object_type == "Mug")
    outcome = oracle.run_episode(sim, None, MUG)
    assert outcome.answer is True and outcome.status == "goal_reached"
    mugs = [o for o in outcome.knowledge.objects() if o.object_class == "Mug"]
    assert [outcome.knowledge.receptacle(m.container).record.instance_id for m in mugs] == [cabinet]
    assert any("openobject" in action for entry in outcome.trace for action in entry["actions"])


def test_no_after_checking_every_capable_receptacle(sim, oracle):
    assert truth(sim, BOWL) is False
    outcome = oracle.run_episode(sim, None, BOWL)
    assert outcome.answer is False and outcome.status == "goal_reached"
    capable = [r for r in outcome.knowledge.receptacles() if can_contain(r.receptacle_class, "Bowl")]
    assert len(capable) == sum(can_contain(r.iquad_type, "Bowl") for r in LAYOUT.receptacles) > 5
    assert all(r.status.checked for r in capable)
    assert not any(obj.is_open for obj in sim.metadata().objects)


def test_counting_gets_the_count(sim, oracle):
    count = truth(sim, POTATOES)
    assert count >= 2
    assert oracle.run_episode(sim, None, POTATOES).answer == count


def test_vsp_ends_with_the_object_in_the_target_and_everything_closed(sim, oracle):
    outcome = oracle.run_episode(sim, None, POTATO_TO_MICROWAVE)
    assert outcome.status == "goal_reached", outcome.trace
    assert vsp_success(POTATO_TO_MICROWAVE, sim.metadata())


@pytest.mark.parametrize("navigation", ["gt", "mapped"])
def test_planner_only_answers_with_both_navigators(sim, navigation):
    outcome = PlannerOnlyAgent(planner=FAST, navigation=NavigationConfig(mode=navigation)).run_episode(sim, None, POTATOES)
    assert outcome.status in ("goal_reached", "impossible")
    assert isinstance(outcome.answer, int) and 0 <= outcome.answer <= 3
    assert outcome.length == sim.steps > 0
    # Every potato it reports is a real one: GT perception has no false positives.
    found = {o.record.instance_id for o in outcome.knowledge.objects() if o.object_class == "Potato"}
    assert found <= {o.object_id for o in sim.metadata().objects if o.object_type == "Potato"} | {None}


def test_planner_only_with_search_unseen_looks_in_closed_receptacles_for_a_vsp_object(sim):
    """The only mug is in a closed cabinet: without searching, Planner Only finds the task
    impossible from what it sees; with `search_unseen` (the default) it opens receptacles that
    can hold a mug until it sees one, then does the task and closes everything."""
    task = VSPEpisode(SCENE, MUG.seed, "Put a mug on a table top.", "Mug", "TableTop")
    blind = PlannerOnlyAgent(planner=FAST, navigation=NavigationConfig(mode="gt"), search_unseen=False)
    outcome = blind.run_episode(sim, None, task)
    assert outcome.status == "impossible" and not vsp_success(task, sim.metadata())
    searching = PlannerOnlyAgent(planner=FAST, navigation=NavigationConfig(mode="gt"))
    outcome = searching.run_episode(sim, None, task)
    assert outcome.status == "goal_reached", outcome.trace
    assert vsp_success(task, sim.metadata())
    opened = [a for t in outcome.trace for a in t["actions"] if a.startswith("(openobject")]
    assert opened, outcome.trace


def test_an_episode_survives_a_planner_timeout(sim):
    outcome = OracleAgent(planner=FAST, planner_timeout=1e-3).run_episode(sim, None, MUG)
    assert outcome.status == "planner_failed"
    assert "timeout" in outcome.trace[-1]["message"]
    assert outcome.answer in (True, False)


def test_mapped_free_space_agrees_with_the_true_grid_where_observed(sim):
    from hiprl.controllers import Actor, Explorer, Navigator, Observer, Scanner
    from hiprl.knowledge import FREE, OCCUPIED, UNKNOWN, GridFrame, KnowledgeState
    from hiprl.perception import DetectionFusion, GroundTruthDetector

    actor = Actor(sim, 500)
    actor.reset(MUG.seed)
    frame = GridFrame.around(sim.layout.floor, margin=4)
    knowledge = KnowledgeState(frame)
    navigator = Navigator(knowledge.view, knowledge.claim_space(), actor, NavigationConfig(mode="mapped"),
                          sim.intrinsics)
    observer = Observer(actor, GroundTruthDetector(), DetectionFusion(knowledge.view, knowledge.claim_detections()),
                        navigator)
    Scanner(actor, observer).run()
    explorer = Explorer(knowledge.view, actor, navigator, observer)
    for _ in range(3):
        explorer.run()
    truth, cells = frame.grid_of_cells(sim.layout.floor), knowledge.view.space.cells
    occupied = cells == OCCUPIED
    assert occupied.sum() > 50 and (truth[occupied] == OCCUPIED).mean() > 0.95
    reachable_seen = (truth == FREE) & (cells != UNKNOWN)
    assert reachable_seen.sum() > 0.6 * (truth == FREE).sum()
    assert (cells[reachable_seen] == FREE).mean() > 0.95
    # Not asserted: cells it calls free are reachable. Floor between the furniture and the
    # reachable grid looks free from depth; a refused MoveAhead marks such a cell occupied.


class IdlessDetector(GroundTruthDetector):
    """GT masks and depth with the ids dropped: what a learned detector knows of an object."""

    def detect(self, observation, intrinsics):
        return [replace(d, instance_id=None) for d in super().detect(observation, intrinsics)]


class RecordedSimulator:
    """The simulator, with every action it was given kept."""

    def __init__(self, sim):
        self.sim, self.actions = sim, []

    def step(self, action, modalities=None):
        self.actions.append(action)
        return self.sim.step(action, modalities)

    def __getattr__(self, name):
        return getattr(self.sim, name)


# Spawn seed 6 puts a potato where Planner Only sees it from the start (it does not explore).
POTATO_IN_VIEW_TO_MICROWAVE = VSPEpisode(SCENE, 6, "Put a potato in the microwave.", "Potato", "Microwave")


def test_without_ids_interactions_name_image_points_and_the_task_is_done(sim):
    recorded = RecordedSimulator(sim)
    agent = PlannerOnlyAgent(planner=FAST, perception=IdlessDetector())
    outcome = agent.run_episode(recorded, None, POTATO_IN_VIEW_TO_MICROWAVE)
    assert outcome.status == "goal_reached", outcome.trace
    assert vsp_success(POTATO_IN_VIEW_TO_MICROWAVE, sim.metadata())
    interactions = [a for a in recorded.actions if a.name in INTERACTION_ACTIONS]
    assert {a.name for a in interactions} >= {"PickupObject", "PutObject", "OpenObject"}
    assert all(a.object_id is None and a.point is not None for a in interactions)
