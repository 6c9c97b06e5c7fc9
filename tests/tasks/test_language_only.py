import pytest
import torch

from hiprl.artifacts import CheckpointError
from hiprl.learning.language_only import (
    DEFAULT_CHECKPOINT,
    LanguageOnlyModel,
    accuracy_by_type,
    train_language_only,
)
from hiprl.tasks import iqa_episodes


@pytest.fixture(scope="module")
def model():
    return train_language_only(iqa_episodes("train", count=6000), seed=0, epochs=2)


def test_unseen_accuracy_is_near_the_balanced_prior(model):
    accuracy = accuracy_by_type(model, iqa_episodes("unseen"))
    assert abs(accuracy["existence"] - 0.5) < 0.08
    assert abs(accuracy["contains"] - 0.5) < 0.08
    assert abs(accuracy["counting"] - 0.25) < 0.08


def test_answers_have_the_questions_type(model):
    assert isinstance(model.answer("Is there a mug in the fridge?"), bool)
    assert model.answer("How many mugs are there in the room?") in (0, 1, 2, 3)
    with pytest.raises(ValueError, match="not an IQUAD question"):
        model.answer("What color is the ottoman?")


def test_training_is_deterministic_given_the_seed(model):
    again = train_language_only(iqa_episodes("train", count=6000), seed=0, epochs=2)
    assert all(torch.equal(a, b) for a, b in zip(model.state_dict().values(), again.state_dict().values()))


def test_save_and_load_keep_the_answers(model, tmp_path):
    path = tmp_path / "language_only.pt"
    model.save(path)
    questions = [e.question for e in iqa_episodes("unseen", count=90)]
    assert LanguageOnlyModel.load(path).answer_many(questions) == model.answer_many(questions)


def test_the_shipped_checkpoint_loads():
    assert isinstance(LanguageOnlyModel.load(DEFAULT_CHECKPOINT).answer("Do we have any apples?"), bool)


def test_missing_or_foreign_checkpoints_are_one_line_errors(tmp_path):
    with pytest.raises(CheckpointError, match="no Language Only checkpoint at .*python -m hiprl.learning.language_only"):
        LanguageOnlyModel.load(tmp_path / "absent.pt")
    foreign = tmp_path / "foreign.pt"
    torch.save({"format": "something-else"}, foreign)
    with pytest.raises(CheckpointError, match="not a hiprl-language-only/1 checkpoint"):
        LanguageOnlyModel.load(foreign)
    other_size = tmp_path / "other_size.pt"
    saved = {"format": "hiprl-language-only/1", "words": ["<pad>", "<unk>"], "embedding_dim": 4,
             "state": LanguageOnlyModel.load(DEFAULT_CHECKPOINT).state_dict()}
    torch.save(saved, other_size)
    with pytest.raises(CheckpointError, match="does not fit"):
        LanguageOnlyModel.load(other_size)
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a torch file")
    with pytest.raises(CheckpointError, match="cannot read"):
        LanguageOnlyModel.load(garbage)
