"""Statistics of runs: bootstrap estimates, paired differences, accuracy per question type."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hiprl.runner.report.runs import SCORE, Run, episode_key
from hiprl.tasks.eqa import QUESTION_TYPES as EQA_QUESTION_TYPES
from hiprl.tasks.templates import QUESTION_TYPES as IQA_QUESTION_TYPES

#: The question types a task's accuracy is broken down by (IQUAD V1's, EQA V1's).
QUESTION_TYPES: dict[str, tuple[str, ...]] = {"iqa": IQA_QUESTION_TYPES, "eqa": EQA_QUESTION_TYPES}
RESAMPLES = 1000


@dataclass(frozen=True)
class Estimate:
    value: float | None
    low: float | None = None
    high: float | None = None

    def interval(self) -> str:
        return "" if self.low is None else f" [{self.low}, {self.high}]"


@dataclass
class Stats:
    """A run's (or a derived row's) numbers over its episodes, with 95% bootstrap intervals."""

    n: int
    score: Estimate
    length: Estimate
    spl: Estimate
    sspl: Estimate
    derived_from: Path | None = None  # the run whose reference columns gave these numbers
    by_type: dict[str, tuple[int, Estimate]] = field(default_factory=dict)


def _percentiles(samples: np.ndarray) -> tuple[float | None, float | None]:
    samples = samples[np.isfinite(samples)]
    if not len(samples):
        return None, None
    low, high = np.percentile(samples, [2.5, 97.5])
    return float(low), float(high)


def bootstrap_stats(success: np.ndarray, length: np.ndarray, shortest: np.ndarray | None,
                    baseline: np.ndarray | None, task: str, resamples: int = RESAMPLES,
                    seed: int = 0) -> Stats:
    """Accuracy or success, mean length, SPL and SSPL (hiprl.tasks.metrics' formulas) with
    percentile intervals over `resamples` resamplings of the episodes (seeded)."""
    success, length = success.astype(float), length.astype(float)
    n = len(success)
    rng = np.random.default_rng(seed)
    index = rng.integers(0, n, size=(resamples, n)) if resamples > 0 else np.zeros((0, n), int)

    def estimate(values: np.ndarray, samples: np.ndarray) -> Estimate:
        low, high = _percentiles(samples) if resamples > 0 else (None, None)
        return Estimate(float(values), low, high)

    score = estimate(success.mean(), success[index].mean(axis=1))
    mean_length = estimate(length.mean(), length[index].mean(axis=1))
    spl = sspl = Estimate(None)
    if shortest is not None:
        longest = np.maximum(length, shortest)
        efficiency = np.where(success > 0, np.where(longest == 0, 1.0, shortest / np.where(longest == 0, 1, longest)), 0)
        spl_samples = efficiency[index].mean(axis=1)
        spl = estimate(efficiency.mean(), spl_samples)
        # Question answering shifts by Language Only's accuracy; a VSP task is never done standing still.
        b = baseline.astype(float) if (SCORE[task] == "accuracy" and baseline is not None) else np.zeros(n)
        with np.errstate(divide="ignore", invalid="ignore"):
            b_samples = b[index].mean(axis=1)
            sspl_samples = (success[index].mean(axis=1) - b_samples) / (1 - b_samples) * spl_samples
        b_mean = b.mean()
        if b_mean < 1:
            sspl = estimate((success.mean() - b_mean) / (1 - b_mean) * efficiency.mean(), sspl_samples)
    return Stats(n, score, mean_length, spl, sspl)


def column(rows: list[dict], key: str) -> np.ndarray | None:
    values = [row.get(key) for row in rows]
    return None if any(value is None for value in values) else np.array(values, dtype=float)


def run_stats(run: Run, resamples: int = RESAMPLES, seed: int = 0) -> Stats | None:
    """A complete run's numbers: from its episodes with intervals, else metrics.json's alone."""
    if run.status != "complete":
        return None
    if not run.rows:
        metrics = run.metrics or {}
        return Stats(int(metrics.get("episodes") or 0), Estimate(metrics.get(SCORE[run.task])),
                     Estimate(metrics.get("episode_length")), Estimate(metrics.get("spl")),
                     Estimate(metrics.get("sspl")))
    rows = run.rows
    stats = bootstrap_stats(column(rows, "success"), column(rows, "length"), column(rows, "shortest_path_length"),
                            column(rows, "baseline_success"), run.task, resamples, seed)
    if run.task in QUESTION_TYPES:
        stats.by_type = by_question_type(rows, "success", run.task, resamples, seed)
    return stats


def derived_stats(kind: str, source: Run, resamples: int = RESAMPLES, seed: int = 0) -> Stats | None:
    """The planner with global information ("oracle") or Language Only ("language_only") read
    from a run's reference columns: each episode's l_i, the reference's and the baseline's success."""
    rows = source.rows or []
    shortest, baseline = column(rows, "shortest_path_length"), column(rows, "baseline_success")
    success = column(rows, "reference_success" if kind == "oracle" else "baseline_success")
    if not rows or shortest is None or success is None:
        return None
    length = shortest if kind == "oracle" else np.zeros(len(rows))
    stats = bootstrap_stats(success, length, shortest, baseline, source.task, resamples, seed)
    stats.derived_from = source.path
    if source.task in QUESTION_TYPES:
        stats.by_type = by_question_type(rows, "reference_success" if kind == "oracle" else "baseline_success",
                                         source.task, resamples, seed)
    return stats


def question_type(row: dict, task: str = "iqa") -> str | None:
    """The type of an episode's question (IQUAD's or EQA's), None for a row without one."""
    if task == "eqa":
        from hiprl.tasks.eqa import parse_question
    else:
        from hiprl.tasks.iqa import parse_question

    try:
        return parse_question(row["question"]).type
    except (KeyError, ValueError):
        return None


def by_question_type(rows: list[dict], key: str, task: str = "iqa", resamples: int = RESAMPLES,
                     seed: int = 0) -> dict[str, tuple[int, Estimate]]:
    """Accuracy (of `key`) per question type of the task: (episodes, estimate with interval)."""
    grouped: dict[str, list[float]] = defaultdict(list)
    for row in rows:
        kind = question_type(row, task)
        if kind is not None:
            grouped[kind].append(float(bool(row.get(key))))
    result = {}
    for kind in QUESTION_TYPES[task]:
        if grouped[kind]:
            values = np.array(grouped[kind])
            result[kind] = (len(values), bootstrap_stats(values, np.zeros(len(values)), None, None, task,
                                                         resamples, seed).score)
    return result


def paired_difference(a: Run, b: Run, resamples: int = RESAMPLES, seed: int = 0) -> dict[str, Any] | None:
    """a minus b on their shared episodes: score and length, with paired bootstrap intervals,
    and the episodes only one of them solved."""
    if not a.rows or not b.rows:
        return None
    b_rows = {episode_key(row): row for row in b.rows}
    pairs = [(row, b_rows[episode_key(row)]) for row in a.rows if episode_key(row) in b_rows]
    if not pairs:
        return None
    success = np.array([[float(x["success"]), float(y["success"])] for x, y in pairs])
    length = np.array([[float(x["length"]), float(y["length"])] for x, y in pairs])
    score_diff, length_diff = success[:, 0] - success[:, 1], length[:, 0] - length[:, 1]
    rng = np.random.default_rng(seed)
    index = rng.integers(0, len(pairs), size=(resamples, len(pairs)))
    score = Estimate(float(score_diff.mean()), *_percentiles(score_diff[index].mean(axis=1)))
    steps = Estimate(float(length_diff.mean()), *_percentiles(length_diff[index].mean(axis=1)))
    return {"n": len(pairs), "score": score, "length": steps, "wins": int((score_diff > 0).sum()),
            "losses": int((score_diff < 0).sum())}
