"""EQA's questions: uniqueness rules, true answers, blacklists, the entropy filter, splits,
determinism, the parser, start poses and bad input.

Most tests check every question the unseen houses ask before the entropy filter (the filter only
removes questions). The tests marked slow need the filter's statistics, which generate all 648
training houses (about 25 CPU seconds).
"""

from __future__ import annotations

import math
from collections import Counter

import pytest

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.sim.house import HouseSimulator
from hiprl.sim.house_layout import EQA_START_ACTIONS, HORIZONS, UNSEEN_HOUSES, load_house
from hiprl.tasks import eqa
from hiprl.tasks.eqa import (
    ANSWER_VOCABULARY,
    ANSWERS,
    BLACKLISTS,
    NEXT_TO_GAP,
    SPLIT_SIZES,
    EQAEpisode,
    EQAQuestion,
    eqa_answer,
    eqa_episode,
    eqa_episodes,
    is_unpredictable,
    parse_question,
)


@pytest.fixture(scope="module")
def unseen_asked():
    return list(eqa.split_questions("unseen"))


@pytest.fixture(scope="module")
def metadata():
    """The true state of a small unseen house (3 rooms, all four question types, no piano)."""
    with HouseSimulator("house-unseen-1", 32, 32, modalities=()) as simulator:
        simulator.reset(0)
        return simulator.metadata()


@pytest.fixture(scope="module")
def unseen_episodes():
    return eqa_episodes("unseen")


def footprint_gap(a, b) -> float:
    gap_x = max(a.box_min[0] - b.box_max[0], b.box_min[0] - a.box_max[0], 0.0)
    gap_z = max(a.box_min[2] - b.box_max[2], b.box_min[2] - a.box_max[2], 0.0)
    return math.hypot(gap_x, gap_z)


def test_every_type_is_asked_with_answers_from_its_vocabulary(unseen_asked):
    assert {a.question.type for a in unseen_asked} == set(eqa.QUESTION_TYPES)
    assert len(set(ANSWER_VOCABULARY)) == len(ANSWER_VOCABULARY)
    for asked in unseen_asked:
        assert asked.answer in ANSWERS[asked.question.type]
        assert set(ANSWERS[asked.question.type]) <= set(ANSWER_VOCABULARY)


def test_each_question_names_one_object_of_its_house(unseen_asked):
    for asked in unseen_asked:
        house, question = load_house(asked.house), asked.question
        subject = house.object(asked.object_id)
        assert subject.object_type == question.object
        if question.room is None:
            assert [o.object_type for o in house.objects].count(question.object) == 1
        else:
            rooms = [r for r in house.rooms if r.room_type == question.room]
            assert [r.room_id for r in rooms] == [subject.room]
            in_room = [o.object_type for o in house.objects if o.room == subject.room]
            assert in_room.count(question.object) == 1


def test_answers_are_the_houses_truth(unseen_asked):
    for asked in unseen_asked:
        house, question = load_house(asked.house), asked.question
        subject = house.object(asked.object_id)
        if question.type == "location":
            assert asked.answer == house.room(subject.room).room_type
        elif question.type in ("color", "color_room"):
            assert asked.answer == subject.colour
        else:
            assert [o.object_type for o in related(house, subject, question.relation)] == [asked.answer]


def related(house, subject, relation: str) -> list:
    """What a relate question asks for, read off how the houses were built (each thing's
    `support`), not off the boxes as the questions read it."""
    if relation == "next to":
        return [o for o in house.objects if o.room == subject.room and o is not subject and o.support is None
                and subject.support is None and footprint_gap(o, subject) <= NEXT_TO_GAP]
    if relation in ("on", "above"):
        return [o for o in house.objects if o.support == subject.object_id and o.mounted == (relation == "above")]
    hanging = relation == "under"
    return [house.object(subject.support)] if subject.support and subject.mounted == hanging else []


@pytest.mark.slow
def test_every_preposition_is_asked_and_kept(unseen_episodes):
    """Things on furniture and hung over it give on, below, above and under questions that the
    entropy filter keeps, beside next to's."""
    kept = {episode.relation for episode in unseen_episodes if episode.type == "relate"}
    assert kept == set(eqa.RELATIONS)
    assert parse_question("what is under the television in the living room?") == EQAQuestion(
        "relate", "television", "living room", "under")


def test_answers_from_the_simulators_metadata_agree(unseen_asked, metadata):
    episodes = [eqa_episode(a.house, a.question, seed=3) for a in unseen_asked if a.house == metadata.scene]
    assert {e.type for e in episodes} == set(eqa.QUESTION_TYPES)
    for episode in episodes:
        assert eqa_answer(episode, metadata) == episode.answer
        assert eqa_answer(episode.question, metadata) == episode.answer
        assert eqa_answer(parse_question(episode.question), metadata) == episode.answer


def test_blacklisted_classes_are_never_asked_about(unseen_asked):
    assert "plant" in BLACKLISTS["color"] and "bed" in BLACKLISTS["location"]
    for asked in unseen_asked:
        assert asked.question.object not in BLACKLISTS[asked.question.type]


def test_the_entropy_filter_drops_predictable_questions():
    # "What is next to the chair in the living room?": nearly always the table it stands at.
    assert not is_unpredictable(Counter({"table": 142, "sofa": 2, "plant": 3}))
    # Four different answers, but in too few houses to judge.
    assert not is_unpredictable(Counter({"red": 1, "blue": 1, "green": 1, "grey": 1}))
    assert is_unpredictable(Counter({"white": 9, "grey": 8, "black": 10}))


def test_parse_question_round_trips_every_question(unseen_asked):
    for question in {asked.question for asked in unseen_asked}:
        assert parse_question(question.text) == question
        assert parse_question("  " + question.text.upper().rstrip("?") + " ") == question
    assert parse_question("what is next to the tv stand in the living room?") == EQAQuestion(
        "relate", "tv_stand", "living room", "next to")


def test_episodes_start_ten_actions_from_their_subject(unseen_asked):
    for asked in unseen_asked[::60]:
        episode = eqa_episode(asked.house, asked.question, seed=7)
        pose = episode.start_pose
        assert pose.horizon == 0 and pose.cell in load_house(episode.house).cells
        assert episode.shortest_path_length == EQA_START_ACTIONS
        assert eqa_episode(asked.house, asked.question, seed=7).start_pose == pose


@pytest.mark.parametrize(("call", "message"), [
    (lambda: eqa_episode(f"house-unseen-{UNSEEN_HOUSES}", "what color is the sofa?"), "unknown house index"),
    (lambda: eqa_episode("house-unseen-0", "how many sofas are in the living room?"), "not an EQA question"),
    (lambda: eqa_episode("house-unseen-0", "what room is the piano located in?"), "holds no piano"),
    (lambda: eqa_episode("house-unseen-0", EQAQuestion("count", "sofa")), "unknown EQA question type"),
    (lambda: eqa_episode("house-unseen-0", EQAQuestion("color", "sofa", room="kitchen")), "names 'kitchen'"),
    (lambda: eqa_episodes("seen"), "unknown EQA split 'seen'"),
    (lambda: eqa_episodes("unseen", seed=-1), "non-negative integer"),
])
def test_bad_input_is_one_clear_line(call, message):
    with pytest.raises(ValueError, match=message) as error:
        call()
    assert "\n" not in str(error.value)


def test_an_answer_about_an_object_the_house_lacks_is_refused(metadata):
    with pytest.raises(ValueError, match="holds no piano"):
        eqa_answer("what color is the piano?", metadata)
    stranger = EQAEpisode(metadata.scene, 0, "what color is the piano?", "color", "piano|1", "piano", None, None,
                          "red")
    with pytest.raises(ValueError, match="holds no piano 'piano|1'"):
        eqa_answer(stranger, metadata)


@pytest.mark.slow
def test_splits_have_eqa_v1s_sizes_and_only_kept_questions(unseen_episodes):
    assert len(unseen_episodes) == SPLIT_SIZES["unseen"] == 853
    assert len(eqa_episodes("train")) == SPLIT_SIZES["train"] == 7_129
    with pytest.raises(ValueError, match="has 853 episodes; asked for 854"):
        eqa_episodes("unseen", count=854)
    answers = eqa.training_answers()
    for episode in unseen_episodes:
        assert is_unpredictable(answers[parse_question(episode.question)])
        assert episode.house.startswith("house-unseen-")


@pytest.mark.slow
def test_same_seed_same_episodes(unseen_episodes):
    assert eqa_episodes("unseen", count=50) == unseen_episodes[:50]
    assert eqa_episodes("unseen", count=50, seed=1) != unseen_episodes[:50]
    first = unseen_episodes[0]
    assert first.start_pose.horizon in HORIZONS and first.shortest_path_length == EQA_START_ACTIONS


@pytest.mark.slow
def test_the_configs_split_names_the_same_episodes(unseen_episodes):
    """The app passes its Split enum: the episodes and their houses' names are the plain split's."""
    from hiprl.config import Split

    assert eqa_episodes(Split.unseen, count=20) == unseen_episodes[:20]
