"""Language Only on EQA (`controller=language_only task=eqa`): a question's commonest answer over
the training houses (hiprl.tasks.eqa.language_only_answer), its type's commonest for a question
never asked there; never the house's.

The tests marked slow use the real training answers, which generate all 648 training houses
(about 25 CPU seconds, once for the module).
"""

from __future__ import annotations

from collections import Counter

import pytest

from hiprl.learning.agents import LanguageOnlyAgent
from hiprl.runner.build import build
from hiprl.runner.evaluate import EpisodeWorker, one_torch_thread
from hiprl.tasks import eqa
from hiprl.tasks.eqa import (
    ANSWER_VOCABULARY,
    ANSWERS,
    EQAQuestion,
    eqa_episode,
    language_only_answer,
    question_texts,
)
from hiprl.tasks.task import EQATask

SOFA_COLOUR = EQAQuestion("color", "sofa")


def commonest(answers: Counter) -> str:
    """The most frequent answer; of several as frequent, the first alphabetically."""
    most = max(answers.values())
    return min(answer for answer, count in answers.items() if count == most)


@pytest.fixture
def fake_training_answers(monkeypatch):
    """A small table of training answers in place of the 648 houses'."""
    table = {
        SOFA_COLOUR: Counter({"blue": 3, "red": 5, "white": 4}),
        EQAQuestion("color", "chair"): Counter({"red": 2, "black": 2, "white": 1}),  # a tie
        EQAQuestion("color_room", "sofa", "living room"): Counter({"grey": 6}),
        EQAQuestion("location", "chair"): Counter({"kitchen": 2, "office": 1}),
        EQAQuestion("location", "sofa"): Counter({"office": 1, "living room": 2}),
    }
    eqa._type_answers.cache_clear()
    monkeypatch.setattr(eqa, "training_answers", lambda: table)
    yield table
    eqa._type_answers.cache_clear()  # the real table's type totals, when next asked


def test_the_answer_is_the_questions_commonest_training_answer(fake_training_answers):
    assert language_only_answer(SOFA_COLOUR) == "red"
    assert language_only_answer("What color is the sofa") == language_only_answer(SOFA_COLOUR.text) == "red"
    assert language_only_answer("what color is the chair?") == "black"  # tied with red: alphabetically first
    assert language_only_answer("what color is the sofa in the living room?") == "grey"  # not the sofa's "red"
    # Never asked in training: the commonest answer to its type's questions (red 5+2, white 4+1, ...).
    assert language_only_answer("what color is the desk?") == "red"
    assert language_only_answer("what room is the desk located in?") == "kitchen"  # 2 each: kitchen first
    with pytest.raises(ValueError, match="not an EQA question"):
        language_only_answer("is there a mug in the fridge?")


@pytest.fixture(scope="module")
def training_answers():
    return eqa.training_answers()


@pytest.mark.slow
def test_every_question_gets_its_commonest_training_answer_in_its_types_words(training_answers):
    # Ties for the commonest answer occur (25 of the kept questions): the rule is exercised.
    assert any(list(answers.values()).count(max(answers.values())) > 1 for answers in training_answers.values())
    for question, answers in training_answers.items():
        answer = language_only_answer(question)
        assert answer == commonest(answers) == language_only_answer(question.text)
        assert answer in ANSWERS[question.type] and answer in ANSWER_VOCABULARY
    never_asked = [eqa.parse_question(text) for text in question_texts()]
    never_asked = [question for question in never_asked if question not in training_answers]
    assert {question.type for question in never_asked} == set(eqa.QUESTION_TYPES)
    for question in never_asked:
        of_type = sum((a for q, a in training_answers.items() if q.type == question.type), Counter())
        assert language_only_answer(question) == commonest(of_type)


class BlindSimulator:
    """A house that lets the agent reset it and nothing else: no step, render or metadata."""

    def __init__(self, scene: str) -> None:
        self.scene, self.resets = scene, []

    def reset(self, seed, **kwargs) -> None:
        self.resets.append(seed)

    def __getattr__(self, name):
        raise AssertionError(f"Language Only looked at the house: {name}")


@pytest.mark.slow
def test_the_same_question_in_different_houses_gets_the_same_answer(training_answers):
    """The sofa's colour question, asked in unseen houses whose sofas differ in colour."""
    truths = {}
    for asked in eqa.split_questions("unseen"):
        if asked.question == SOFA_COLOUR and asked.question in eqa.kept_questions():
            truths.setdefault(asked.answer, asked.house)
    assert len(truths) >= 2
    agent, guess = LanguageOnlyAgent(), language_only_answer(SOFA_COLOUR)
    for truth, house in truths.items():
        episode = eqa_episode(house, SOFA_COLOUR, seed=5)
        assert episode.answer == truth
        simulator = BlindSimulator(house)
        outcome = agent.run_episode(simulator, EQATask(), episode)
        assert (outcome.answer, outcome.length, outcome.status) == (guess, 0, "answered")
        assert simulator.resets == [5]
    assert guess in truths  # right in one of these houses, so wrong in the others


@pytest.mark.slow
def test_an_evaluation_of_language_only_on_eqa_records_its_answers(training_answers, compose_app):
    """What `python -m hiprl task=eqa controller=language_only` writes for each episode to
    episodes.jsonl (the rows of its EpisodeWorker), here in this process."""
    cfg = compose_app("task=eqa", "controller=language_only", "eval.episodes=3")
    episodes = build(cfg.task).episodes(cfg.split, count=cfg.eval.episodes, seed=cfg.seed)
    worker = EpisodeWorker(cfg)
    try:
        with one_torch_thread():
            rows = [worker.run(episode) for episode in episodes]
    finally:
        worker.simulator.close()
        worker.reference.planner.close()
    assert len(rows) == 3
    for episode, row in zip(episodes, rows):
        assert (row["scene"], row["question"], row["truth"]) == (episode.house, episode.question, episode.answer)
        assert row["answer"] == language_only_answer(episode.question) and row["answer"] in ANSWER_VOCABULARY
        assert (row["length"], row["status"], row["controllers"]) == (0, "answered", [])
        assert row["success"] == (row["answer"] == row["truth"])
        assert row["baseline_success"] == row["success"]  # the baseline is Language Only too
        assert row["shortest_path_length"] > 0  # the oracle's path, for SPL
