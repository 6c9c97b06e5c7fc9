"""The paper's metrics over evaluated episodes.

- accuracy (IQA, EQA) or success (VSP): the fraction of successful episodes, mu;
- episode length: mean primitive actions p_i (every action counts);
- SPL = mean_i S_i * l_i / max(p_i, l_i), l_i the path length of the planner
  with global information (an episode with l_i = p_i = 0 that succeeds scores 1);
- SSPL = (mu - b) / (1 - b) * SPL, b the Language Only accuracy for IQA and EQA
  and 0 for VSP (an agent that cannot move never finishes a VSP task).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

from hiprl.tasks.iqa import Answer

TASKS: tuple[str, ...] = ("iqa", "vsp", "eqa")
SUCCESS_KEY: dict[str, str] = {"iqa": "accuracy", "vsp": "success", "eqa": "accuracy"}


@dataclass(frozen=True)
class EpisodeRecord:
    """One evaluated episode, as episodes.jsonl stores it."""

    scene: str
    seed: int
    text: str  # the question (IQA, EQA) or the task (VSP)
    answer: Answer | str | None  # the answer given (IQA, EQA; None if none was given or for VSP)
    truth: Answer | str | None  # the true answer (IQA, EQA; None for VSP)
    success: bool
    length: int  # primitive actions taken, p_i
    shortest_path_length: float | None  # l_i from the planner with global information; None: unknown

    def __post_init__(self) -> None:
        if self.length < 0:
            raise ValueError(f"episode length must be >= 0, got {self.length}")
        if self.shortest_path_length is not None and self.shortest_path_length < 0:
            raise ValueError(f"shortest path length must be >= 0, got {self.shortest_path_length}")

    def to_dict(self) -> dict:
        return asdict(self)


def path_efficiency(record: EpisodeRecord) -> float:
    """S_i * l_i / max(p_i, l_i) for one episode with a known l_i."""
    if not record.success:
        return 0.0
    longest = max(record.length, record.shortest_path_length)
    return 1.0 if longest == 0 else record.shortest_path_length / longest


def summarize(records: Sequence[EpisodeRecord], task: str, baseline_accuracy: float | None = None) -> dict:
    """metrics.json's numbers: episodes, accuracy or success, episode_length, spl, sspl,
    the mean shortest path length and the b used. Means over no episodes, SPL/SSPL when
    some l_i is unknown, and SSPL when b = 1 are None."""
    if task not in TASKS:
        raise ValueError(f"unknown task {task!r}; expected one of {', '.join(TASKS)}")
    b = _baseline(task, baseline_accuracy)
    summary = {"task": task, "episodes": len(records), SUCCESS_KEY[task]: None, "episode_length": None,
               "spl": None, "sspl": None, "shortest_path_length": None, "baseline_accuracy": b}
    if not records:
        return summary
    mu = sum(record.success for record in records) / len(records)
    summary[SUCCESS_KEY[task]] = mu
    summary["episode_length"] = sum(record.length for record in records) / len(records)
    if all(record.shortest_path_length is not None for record in records):
        spl = sum(path_efficiency(record) for record in records) / len(records)
        summary["shortest_path_length"] = sum(record.shortest_path_length for record in records) / len(records)
        summary["spl"] = spl
        if b < 1:  # a baseline that answers everything right leaves nothing to shift by
            summary["sspl"] = (mu - b) / (1 - b) * spl
    return summary


def _baseline(task: str, baseline_accuracy: float | None) -> float:
    if task == "vsp":
        if baseline_accuracy not in (None, 0, 0.0):
            raise ValueError(f"VSP's SSPL baseline is 0 (no task is done without moving), got {baseline_accuracy}")
        return 0.0
    if baseline_accuracy is None:
        raise ValueError(f"{task.upper()}'s SSPL needs the Language Only accuracy as baseline_accuracy")
    if not 0 <= baseline_accuracy <= 1:
        raise ValueError(f"baseline accuracy must be in [0, 1], got {baseline_accuracy}")
    return float(baseline_accuracy)
