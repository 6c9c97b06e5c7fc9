"""The planning agents on EQA: the house's landmarks, the paper's goal, the rule-based Answerer."""

from __future__ import annotations

import pytest

from hiprl.controllers import OracleAgent, PlannerOnlyAgent, RandomAgent
from hiprl.sim.house import HouseSimulator
from hiprl.sim.house_layout import COLOURS
from hiprl.tasks.eqa import ANSWERS, eqa_episode
from hiprl.tasks.task import EQATask

TASK = EQATask()


@pytest.fixture(scope="module")
def house():
    with HouseSimulator("house-unseen-1") as sim:
        yield sim


def test_planner_only_finds_what_is_next_to_the_subject(house):
    episode = eqa_episode("house-unseen-1", "what is next to the sink in the bathroom?", seed=7)
    outcome = PlannerOnlyAgent().run_episode(house, TASK, episode)
    assert outcome.status == "goal_reached"
    assert TASK.score(episode, outcome, house.metadata()).success, outcome.answer
    # It went and looked at the sink: its record is checked.
    assert any(k.receptacle_class == "sink" and k.status.checked for k in outcome.knowledge.receptacles())


def test_random_answers_a_word_of_the_questions_type(house):
    """The floor baseline guesses on EQA too, among the answers the question's type can have."""
    for text, asks in (("what color is the shower?", "color"), ("what is next to the sink in the bathroom?", "relate")):
        episode = eqa_episode("house-unseen-1", text, seed=3)
        outcome = RandomAgent(steps=3).run_episode(house, TASK, episode)
        assert outcome.answer in ANSWERS[asks]


class PoseRecorder:
    """A house simulator that keeps every pose the agent takes."""

    def __init__(self, sim):
        self.sim, self.poses = sim, []

    def step(self, action, modalities=None):
        result = self.sim.step(action, modalities)
        self.poses.append(result.observation.pose)
        return result

    def __getattr__(self, name):
        return getattr(self.sim, name)


def test_looking_through_a_doorway_sees_both_rooms(house):
    """A doorway walked to is checked, and the agent looks into the rooms on both sides of it."""
    episode = eqa_episode("house-unseen-1", "what color is the shower?", seed=3)
    recorder = PoseRecorder(house)
    outcome = PlannerOnlyAgent().run_episode(recorder, TASK, episode)
    checked = [k for k in outcome.knowledge.receptacles() if k.receptacle_class == "doorway" and k.status.checked]
    assert checked, "the shower is behind a doorway from this start"
    for doorway in checked:
        pose = doorway.record.interaction_pose
        headings = {p.rotation for p in recorder.poses if (p.x, p.z) == (pose.x, pose.z)}
        assert {pose.rotation, (pose.rotation + 180) % 360} <= headings
    for entry in outcome.trace:
        assert all(a.startswith("(gotolocation") for a in entry["actions"])  # nothing in a house opens


def test_the_oracle_names_a_colour_and_knows_the_way(house):
    episode = eqa_episode("house-unseen-1", "what color is the shower?", seed=3)
    oracle = OracleAgent().run_episode(house, TASK, episode)
    assert oracle.status == "goal_reached" and oracle.answer in COLOURS
    assert oracle.length <= episode.shortest_path_length + 8  # to its viewing pose, by the shortest way


def test_a_subject_in_another_room_type_is_left_out_of_the_problem():
    """"The chair in the gym": with every landmark known, only the gym's chair is a subject."""
    from hiprl.controllers.agents import EpisodeControllers
    from hiprl.controllers.navigator import NavigationConfig
    from hiprl.perception import GroundTruthDetector
    from hiprl.planning import DOMAIN_PATH, FastDownwardPlanner, load_domain

    with HouseSimulator("house-unseen-0") as sim:
        episode = eqa_episode("house-unseen-0", "what color is the chair in the gym?", seed=1)
        run = EpisodeControllers(sim, episode, GroundTruthDetector(), NavigationConfig(mode="gt"),
                                 FastDownwardPlanner(), load_domain(DOMAIN_PATH), max_steps=100, planner_timeout=5.0,
                                 merge_iou=0.3, replan_every_step=False, receptacles_known=True)
        state, _, _ = run.planner.planning_state()
        chairs = {r.id for r in state.receptacles if r.receptacle_class == "chair"}
        gym_chairs = {k.record_id for k in run.knowledge.view.receptacles()
                      if k.receptacle_class == "chair"
                      and sim.layout.room(sim.layout.object(k.record.instance_id).room).room_type == "gym"}
        assert chairs == gym_chairs and len(gym_chairs) == 1
        run.planner.planner.close()
