"""Language Only: answers an IQA question from its words alone, never looking at
the room. Its accuracy is SSPL's b: the part of an agent's accuracy that the
question's wording already gives away.

The model is a bag of word embeddings feeding answer logits over
yes, no, 0, 1, 2, 3, with the answers the question's type cannot have masked
out. Trained on the training split's questions, whose answers are balanced,
it should land near the prior: about 50% on yes/no questions and 25% on
counting questions.

Train and ship the checkpoint with
`python -m hiprl.learning.language_only --out hiprl/learning/checkpoints/language_only.pt`.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import torch
from torch import nn

from hiprl.artifacts import CheckpointError, read_checkpoint
from hiprl.learning.vocabulary import Vocabulary, default_vocabulary
from hiprl.tasks.iqa import Answer, IQAEpisode, iqa_episodes, parse_question
from hiprl.tasks.templates import QUESTION_TYPES

FORMAT = "hiprl-language-only/1"
DEFAULT_CHECKPOINT = Path(__file__).resolve().parent / "checkpoints" / "language_only.pt"
ANSWERS: tuple[Answer, ...] = (True, False, 0, 1, 2, 3)
_ALLOWED = {  # which of ANSWERS each question type can have
    "existence": (True, True, False, False, False, False),
    "counting": (False, False, True, True, True, True),
    "contains": (True, True, False, False, False, False),
}


def _answer_index(answer: Answer) -> int:
    # bool before int: True == 1 in Python, but yes is not the count 1.
    return ANSWERS.index(answer) if isinstance(answer, bool) else 2 + int(answer)


class LanguageOnlyModel(nn.Module):
    def __init__(self, vocabulary: Vocabulary, embedding_dim: int = 16):
        super().__init__()
        self.vocabulary = vocabulary
        self.embedding_dim = embedding_dim
        self.words = nn.EmbeddingBag(len(vocabulary), embedding_dim, mode="mean", padding_idx=0)
        self.head = nn.Linear(embedding_dim, len(ANSWERS))
        self.register_buffer("allowed", torch.tensor([_ALLOWED[kind] for kind in QUESTION_TYPES]))

    def encode(self, questions: Sequence[str]) -> tuple[torch.Tensor, torch.Tensor]:
        """(token ids padded per row, question type indices) of a batch of questions."""
        ids = [torch.tensor(self.vocabulary.encode(text)) for text in questions]
        types = torch.tensor([QUESTION_TYPES.index(parse_question(text).type) for text in questions])
        return nn.utils.rnn.pad_sequence(ids, batch_first=True, padding_value=0), types

    def forward(self, tokens: torch.Tensor, types: torch.Tensor) -> torch.Tensor:
        logits = self.head(self.words(tokens))
        return logits.masked_fill(~self.allowed[types], float("-inf"))

    @torch.no_grad()
    def answer_many(self, questions: Sequence[str]) -> list[Answer]:
        if not questions:
            return []
        best = self(*self.encode(questions)).argmax(dim=1)
        return [ANSWERS[int(i)] for i in best]

    def answer(self, question: str) -> Answer:
        """yes/no as a bool, a count as an int 0..3; ValueError if not an IQUAD question."""
        return self.answer_many([question])[0]

    def save(self, path: str | Path) -> None:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        torch.save(
            {"format": FORMAT, "words": list(self.vocabulary.words), "embedding_dim": self.embedding_dim,
             "state": self.state_dict()},
            path,
        )

    @classmethod
    def load(cls, path: str | Path = DEFAULT_CHECKPOINT) -> LanguageOnlyModel:
        """The model saved at `path`; CheckpointError (one line) if missing or not such a checkpoint."""
        path = Path(path)
        how = f"train one with `python -m hiprl.learning.language_only --out {path}`"
        saved = read_checkpoint(path, FORMAT, how, what="Language Only checkpoint", weights_only=True)
        model = cls(Vocabulary(tuple(saved["words"])), saved["embedding_dim"])
        try:
            model.load_state_dict(saved["state"])
        except RuntimeError:
            raise CheckpointError(f"{path} does not fit the Language Only model: {how}") from None
        return model.eval()


def train_language_only(
    episodes: Sequence[IQAEpisode],
    seed: int = 0,
    epochs: int = 3,
    batch_size: int = 256,
    learning_rate: float = 0.02,
    embedding_dim: int = 16,
) -> LanguageOnlyModel:
    """Fit the model to the episodes' questions and answers (cross entropy, Adam);
    the same episodes and seed give the same weights."""
    if not episodes:
        raise ValueError("Language Only needs at least one training question")
    if epochs < 1 or batch_size < 1:
        raise ValueError(f"epochs and batch_size must be at least 1, got {epochs} and {batch_size}")
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # a model this small only loses time to threads
    try:
        with torch.random.fork_rng():  # leaves the caller's torch RNG as it was
            torch.manual_seed(seed)
            model = LanguageOnlyModel(default_vocabulary(), embedding_dim)
            tokens, types = model.encode([episode.question for episode in episodes])
            targets = torch.tensor([_answer_index(episode.answer) for episode in episodes])
            optimiser = torch.optim.Adam(model.parameters(), lr=learning_rate)
            for _ in range(epochs):
                for batch in torch.randperm(len(episodes)).split(batch_size):
                    loss = nn.functional.cross_entropy(model(tokens[batch], types[batch]), targets[batch])
                    optimiser.zero_grad()
                    loss.backward()
                    optimiser.step()
    finally:
        torch.set_num_threads(threads)
    return model.eval()


def accuracy_by_type(model: LanguageOnlyModel, episodes: Sequence[IQAEpisode]) -> dict[str, float]:
    """Fraction answered right, per question type present and over all ("all")."""
    given = model.answer_many([episode.question for episode in episodes])
    right = [_answer_index(answer) == _answer_index(episode.answer) for answer, episode in zip(given, episodes)]
    result = {}
    for kind in QUESTION_TYPES:
        marks = [ok for ok, episode in zip(right, episodes) if episode.type == kind]
        if marks:
            result[kind] = sum(marks) / len(marks)
    if right:
        result["all"] = sum(right) / len(right)
    return result


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Train the Language Only IQA baseline on the training split.")
    parser.add_argument("--out", type=Path, default=DEFAULT_CHECKPOINT, help="checkpoint to write")
    parser.add_argument("--seed", type=int, default=0, help="training seed")
    parser.add_argument("--epochs", type=int, default=3)
    args = parser.parse_args(argv)
    model = train_language_only(iqa_episodes("train"), seed=args.seed, epochs=args.epochs)
    model.save(args.out)
    for split in ("seen", "unseen"):
        scores = accuracy_by_type(model, iqa_episodes(split))
        print(f"{split}: " + ", ".join(f"{kind} {100 * value:.1f}%" for kind, value in scores.items()))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
