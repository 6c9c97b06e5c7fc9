"""The agents' logic on a stand-in simulator (tests/controllers/fake_kitchen.py):
a real room's layout as boxes, ray-cast masks and depth, AI2-THOR's rules."""

import itertools

import pytest
from fake_kitchen import FakeKitchen

from hiprl.controllers import NavigationConfig, OracleAgent, PlannerOnlyAgent
from hiprl.planning import FastDownwardPlanner
from hiprl.sim.layout import load_layout
from hiprl.tasks.iqa import IQAEpisode
from hiprl.tasks.vsp import VSPEpisode

SCENE = "FloorPlan1"
# Greedy search, run to its first plan: the default planner's anytime budget buys shorter plans
# at seconds a call, which these tests of behaviour do not need.
FAST = FastDownwardPlanner(search="lazy_greedy([ff()], preferred=[ff()])")




def receptacle(iquad_type: str, index: int = 0):
    return [r for r in load_layout(SCENE).receptacles if r.iquad_type == iquad_type and r.capacity > 0][index]


CABINET = receptacle("Cabinet")
COUNTER = receptacle("TableTop")
SINK = receptacle("Sink")
START = CABINET.opening_pose  # facing the cabinet: Planner Only knows only what it has seen


def kitchen(**contents) -> FakeKitchen:
    return FakeKitchen(SCENE, contents={k.replace("_", "|"): v for k, v in contents.items()}, start=START)


@pytest.fixture(scope="module")
def mug_in_cabinet():
    sim = kitchen(Mug_1=CABINET.object_id)
    question = IQAEpisode(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, True)
    return sim, question, {name: agent.run_episode(sim, None, question) for name, agent in AGENTS.items()}


AGENTS = {
    "oracle": OracleAgent(planner=FAST),
    "planner_only_gt": PlannerOnlyAgent(planner=FAST, navigation=NavigationConfig(mode="gt")),
}


def test_the_mug_hidden_in_a_closed_cabinet_is_found(mug_in_cabinet):
    _, _, outcomes = mug_in_cabinet
    for name, outcome in outcomes.items():
        assert outcome.answer is True, name
        assert outcome.status == "goal_reached"
        assert any("openobject" in a for entry in outcome.trace for a in entry["actions"])
        mug = [o for o in outcome.knowledge.objects() if o.object_class == "Mug"]
        assert len(mug) == 1
        assert outcome.knowledge.receptacle(mug[0].container).record.instance_id == CABINET.object_id


def test_planner_only_gives_up_on_what_it_has_not_seen_and_the_oracle_does_not():
    # The myopia of a planner that plans only with what it knows, when it does not search
    # (search_unseen=False): Planner Only knows only what it saw.
    fridge = receptacle("Fridge")
    sim = kitchen(Apple_1=fridge.object_id)  # out of sight until the fridge is opened
    task = VSPEpisode(SCENE, 0, "Put an apple in the sink.", "Apple", "Sink")
    blind = PlannerOnlyAgent(planner=FAST, navigation=NavigationConfig(mode="gt"), search_unseen=False)
    planner_only = blind.run_episode(sim, None, task)
    assert planner_only.status == "impossible"
    assert not any("openobject" in a for entry in planner_only.trace for a in entry["actions"])
    # It turned through the scan's stops looking for a plan: 12 turns, at the start's horizon
    # first, then at the scan's other horizons.
    horizons = [START.horizon] + [h for h in (30, 0, -30) if h != START.horizon]
    looks = sum(abs(a - b) // 30 for a, b in itertools.pairwise(horizons))
    assert planner_only.length == 12 + looks
    oracle = AGENTS["oracle"].run_episode(sim, None, task)
    assert oracle.status == "goal_reached" and sim.where["Apple|1"] == SINK.object_id
    # The oracle's length l_i is no bound on Planner Only's, though: facing the right cabinet, Planner
    # Only opens it at once while the oracle plans a search of everything it knows. As in the
    # paper, whose shortest-path estimate (88.7) exceeds Planner Only's length with GT navigation (57.0).


def test_planner_only_searching_opens_a_seen_place_where_the_object_can_be():
    # The paper's planner looks wherever it "has observed a location where the object can be":
    # with search_unseen (the default), the fridge seen during the scan is opened.
    fridge = receptacle("Fridge")
    sim = kitchen(Apple_1=fridge.object_id)
    task = VSPEpisode(SCENE, 0, "Put an apple in the sink.", "Apple", "Sink")
    outcome = AGENTS["planner_only_gt"].run_episode(sim, None, task)
    opened = [a for entry in outcome.trace for a in entry["actions"] if a.startswith("(openobject")]
    fridge_record = [r.record_id for r in outcome.knowledge.receptacles() if r.record.instance_id == fridge.object_id]
    assert opened and fridge_record and opened[0].endswith(f" {fridge_record[0]})"), outcome.trace


def test_no_is_answered_after_every_capable_receptacle_was_checked():
    sim = kitchen(Apple_1=COUNTER.object_id)
    question = IQAEpisode(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, False)
    outcome = OracleAgent(planner=FAST).run_episode(sim, None, question)
    assert outcome.answer is False and outcome.status == "goal_reached"
    from hiprl.ontology import can_contain
    capable = [r for r in outcome.knowledge.receptacles() if can_contain(r.receptacle_class, "Mug")]
    assert capable and all(r.status.checked or r.status.unreachable for r in capable)
    assert not any(r.status.opened for r in outcome.knowledge.receptacles())
    assert not sim.opened  # everything closed again


def test_counting_gets_the_count():
    others = [receptacle("Cabinet", 1), receptacle("TableTop", 1)]
    sim = kitchen(Bowl_1=CABINET.object_id, Bowl_2=others[0].object_id, Bowl_3=others[1].object_id)
    question = IQAEpisode(SCENE, 0, "How many bowls are in the room?", "counting", "Bowl", None, 3)
    assert OracleAgent(planner=FAST).run_episode(sim, None, question).answer == 3


def test_vsp_ends_with_the_object_in_the_target_and_everything_closed():
    sim = kitchen(Bowl_1=receptacle("Cabinet", 2).object_id)
    fridge = receptacle("Fridge")
    task = VSPEpisode(SCENE, 0, "Put a bowl in the fridge.", "Bowl", "Fridge")
    outcome = OracleAgent(planner=FAST).run_episode(sim, None, task)
    assert outcome.status == "goal_reached", outcome.trace
    assert sim.where["Bowl|1"] == fridge.object_id and sim.held is None
    assert not sim.opened


def test_a_planner_timeout_is_an_outcome_not_a_crash():
    sim = kitchen(Mug_1=CABINET.object_id)
    question = IQAEpisode(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, True)
    outcome = OracleAgent(planner=FAST, planner_timeout=1e-3).run_episode(sim, None, question)
    assert outcome.status == "planner_failed"
    assert "timeout" in outcome.trace[-1]["message"]
    assert outcome.answer in (True, False)


def test_the_step_budget_ends_an_episode():
    sim = kitchen()
    question = IQAEpisode(SCENE, 0, "Is there a mug in the room?", "existence", "Mug", None, False)
    outcome = OracleAgent(planner=FAST, max_steps=15).run_episode(sim, None, question)
    assert outcome.status == "budget_exhausted" and outcome.length == 15 == sim.steps


def test_the_step_budget_ends_planner_only_while_it_turns():
    sim = kitchen(Apple_1=receptacle("Fridge").object_id)
    task = VSPEpisode(SCENE, 0, "Put an apple in the sink.", "Apple", "Sink")
    outcome = PlannerOnlyAgent(planner=FAST, max_steps=3,
                               navigation=NavigationConfig(mode="gt")).run_episode(sim, None, task)
    assert outcome.status == "budget_exhausted" and outcome.length == 3 == sim.steps



def test_the_trace_names_the_receptacles_each_walk_was_for(mug_in_cabinet):
    """A location's PDDL name is a pose; the trace says which records each GotoLocation went to,
    so that a failed walk can be told apart by what it was for."""
    _, _, outcomes = mug_in_cabinet
    for name, outcome in outcomes.items():
        for entry in (e for e in outcome.trace if e["controller"] == "planner"):
            assert len(entry["destinations"]) == len(entry["actions"]), name
            for action, following, destination in zip(entry["actions"], entry["actions"][1:] + [""],
                                                       entry["destinations"]):
                if not action.startswith("(gotolocation"):
                    assert destination == [], name
                elif following.startswith("(openobject"):  # a walk to open something was for it
                    assert following.strip("()").split()[-1] in destination, name
