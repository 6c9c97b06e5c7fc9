"""HIP-RL's environment on EQA's houses: the map in EQA's classes, the answer head over EQA's
answers, the Stopper's subject-mask channel, and the scripted teacher that does not stop
without an answer."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import torch

from hiprl.controllers.navigator import NavigationConfig
from hiprl.knowledge import Box3D
from hiprl.learning.environment import MetaObservation
from hiprl.learning.hierarchical_env import HierarchicalConfig, HierarchicalEnv
from hiprl.learning.imitation import ScriptedMetaController
from hiprl.learning.kitchen_env import subject_mask
from hiprl.learning.network import MetaControllerNetwork, NetworkConfig, observation_inputs
from hiprl.learning.task_interface import task_interface
from hiprl.learning.vocabulary import UNKNOWN, eqa_vocabulary, tokenize
from hiprl.perception import Detection, GroundTruthDetector
from hiprl.planning import get_planner
from hiprl.sim.house import HouseSimulator
from hiprl.sim.types import AgentPose
from hiprl.tasks.eqa import ANSWER_VOCABULARY, eqa_episode, question_texts

EQA = task_interface("eqa")


@pytest.fixture(scope="module")
def house():
    with HouseSimulator("house-unseen-1") as sim:
        yield sim


def test_the_eqa_environment_shows_its_classes_answers_and_the_subject_in_view(house):
    env = HierarchicalEnv(lambda scene: house, GroundTruthDetector(), NavigationConfig(mode="gt"),
                          get_planner("fast_downward"), HierarchicalConfig(), task="eqa")
    episode = eqa_episode("house-unseen-1", "what is next to the sink in the bathroom?", seed=7)
    observation = env.reset(episode)
    assert observation.object_map.shape[0] == EQA.map_channels == len(EQA.map_classes) + 4
    assert observation.image.shape == (64, 64, 4) and observation.image.dtype == np.uint8
    assert observation.features.shape == (env.feature_dim,)
    assert env.feature_dim == HierarchicalConfig().feature_dim(len(ANSWER_VOCABULARY))
    assert not observation.image[..., 3].any()  # 10 actions from the sink, which is out of view
    # Before anything is seen the goal holds at once: no subject known, no doorway to look through.
    assert env.step(env.actions.index("planner"))[3]["primitive_steps"] == 0
    env.step(env.actions.index("scanner"))  # the look round shows the sink's room through a doorway
    observation, _, done, info = env.step(env.actions.index("planner"))
    assert info["status"] == "goal_reached" and info["primitive_steps"] > 0 and not done
    assert observation.image[..., 3].any()  # the Planner ends looking at the sink
    reading = env.answerer_reading()
    assert reading.sum() == 1 and EQA.answers[int(reading.argmax())] == episode.answer
    _, reward, done, info = env.step(env.actions.index("stopper"), int(reading.argmax()))
    outcome = info["outcome"]
    assert done and outcome.success and outcome.answer == episode.answer and reward > 0
    assert outcome.true_answer == EQA.answer_index(episode.answer)


def test_the_subject_mask_is_the_projected_box_of_the_subjects_detections_only():
    pose = AgentPose(0.0, 0.0, 0, 0)  # at the origin, facing +z, level
    intrinsics = (50.0, 50.0, 50.0, 50.0)  # a 100 x 100 camera
    ahead = Box3D((-0.25, 1.25, 1.75), (0.25, 1.75, 2.25))  # around the camera's axis, 2 m ahead

    def detection(box, object_class="sofa"):
        return Detection(object_class, box, 1.0, 100)

    mask = subject_mask([detection(ahead)], "sofa", pose, intrinsics, (100, 100), 20)
    rows, cols = np.nonzero(mask)
    assert mask.dtype == np.uint8 and set(np.unique(mask)) == {0, 255}
    assert 7 <= rows.min() and rows.max() <= 13 and 7 <= cols.min() and cols.max() <= 13  # the middle
    assert mask[10, 10] == 255 and mask[0, 0] == 0
    behind = Box3D((-0.25, 1.25, -2.25), (0.25, 1.75, -1.75))
    assert not subject_mask([detection(behind), detection(ahead, "chair")], "sofa", pose, intrinsics,
                            (100, 100), 20).any()


def test_an_eqa_network_reads_four_image_channels_and_answers_in_eqa_words():
    config = NetworkConfig(actions=("planner", "stopper"), vocabulary_size=len(eqa_vocabulary()),
                           map_channels=EQA.map_channels, answer_head=True, feature_dim=3, image_size=16,
                           answers=EQA.answers, image_channels=EQA.image_channels, reading_skip=True)
    torch.manual_seed(0)
    network = MetaControllerNetwork(config)
    reading = np.zeros(len(EQA.answers), np.float32)
    reading[EQA.answer_index("red")] = 1.0
    observation = MetaObservation(np.zeros((EQA.map_channels, 5, 5), np.float32), "what color is the sofa?",
                                  np.zeros((16, 16, 4), np.uint8), np.zeros(3, np.float32), reading)
    out = network(observation_inputs(observation, eqa_vocabulary()), network.initial_hidden())
    assert out.answer_logits.shape == (1, len(ANSWER_VOCABULARY))
    # The Answerer's reading goes straight into the logits: an untrained Stopper already answers with it.
    assert EQA.answers[int(out.answer_logits.argmax())] == "red"
    # A kitchen checkpoint's config, saved before these fields, reads as IQA's: no skip, RGB only.
    old = {key: value for key, value in config.to_dict().items()
           if key not in ("answers", "image_channels", "reading_skip", "reading_gain")}
    assert NetworkConfig.from_dict(old).answers == task_interface("iqa").answers
    assert NetworkConfig.from_dict(old).image_channels == 3 and not NetworkConfig.from_dict(old).reading_skip


def test_every_eqa_question_word_is_in_its_vocabulary():
    vocabulary = eqa_vocabulary()
    unknown = vocabulary.words.index(UNKNOWN)
    assert all(unknown not in vocabulary.encode(text) for text in question_texts())
    assert {"color", "located", "next"} <= {word for text in question_texts() for word in tokenize(text)}


def test_the_scripted_teacher_does_not_stop_on_a_goal_without_an_answer():
    actions = ("planner", "explorer", "scanner", "stopper")
    reading = np.zeros(len(EQA.answers), np.float32)
    env = SimpleNamespace(actions=actions, answerer_reading=lambda: reading, has_question=True,
                          last_controller=None, last_status=None, interface=EQA)
    teacher = ScriptedMetaController(env, rounds=1)
    assert [teacher.act(None).action_name for _ in range(2)] == ["scanner", "planner"]
    env.last_controller, env.last_status = "planner", "goal_reached"  # every doorway seen, looked through
    assert teacher.act(None).action_name == "explorer"  # no answer yet: explore on
    reading[EQA.answer_index("red")] = 1.0
    decision = teacher.act(None)
    assert decision.action_name == "stopper" and decision.answer_name == "red"
