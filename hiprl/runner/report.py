"""`python -m hiprl.runner.report DIR... [--out OUTDIR]`: runs laid out as the paper's results.

Reads every run below the given directories (a run is a directory with
`metrics.json` and `episodes.jsonl`; a sweep job that failed leaves
`failed.json`, an interrupted evaluation `episodes.partial.jsonl`) and every
training run's learning curve (`learning_curve.csv`, or a CSV with its
columns), and writes OUTDIR/report.md and OUTDIR/figures/*.png (OUTDIR: the
first DIR unless given):

- Table 1 (unseen rooms; learned detections, GT Detections, GT Detections and
  Nav x Planner Only and HIP-RL, and the planner with global information) and
  Table 2 (HIP-RL on seen and unseen rooms), IQA and VSP, the paper's number
  beside each of ours;
- which differences are real: paired bootstrap intervals of HIP-RL minus
  Planner Only (and Learning Only) on the same episodes;
- the bar chart of accuracy or success per method and task;
- the learning-speed figure: training curves of HIP-RL and Learning Only
  against hierarchical steps, Planner Only's level, the paper's 26k and 120k;
- IQA accuracy by question type (existence, counting, contains).

Every number of ours comes with its episode count and a 95% confidence interval
(percentile bootstrap over episodes, seeded: the report is deterministic). A
cell without a run says so ("no run", "failed", "partial"), never a number.
The planner with global information and Language Only are also known from any
evaluation's own reference columns (every episode's l_i and the baseline's
success); where they have no run of their own, their cells are read from
there and marked †. Runs that fall in one cell: the last one given is shown,
the others are listed. Runs of one task and split over different episodes
cannot be compared: the report says so and stops.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import json
import sys
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hiprl.errors import HiprlError
from hiprl.runner.paper import LEARNING_MARKS, LEVEL_NAMES, TABLE1, paper_value

METHOD_NAMES = {
    "planner_only": "Planner Only",
    "oracle": "Planner With Global Information",
    "hiprl": "HIP-RL",
    "learning_only": "Learning Only",
    "language_only": "Language Only",
    "random": "Random",
    "scripted": "Scripted hierarchy",
    "himn": "HIMN",
}
SCORE = {"iqa": "accuracy", "vsp": "success"}
TASK_NAMES = {"iqa": "IQA", "vsp": "VSP"}
QUESTION_TYPES = ("existence", "counting", "contains")
LEVEL_FREE = ("oracle", "language_only")  # their results do not depend on perception or navigation
RESAMPLES = 1000
CURVE_COLUMNS = ("hierarchical_steps", "success", "return")
REFERENCE_COLUMNS = ("reference_success", "shortest_path_length", "baseline_success")


class ReportError(HiprlError):
    """Nothing to report, or runs that cannot be reported together."""


# ---------------------------------------------------------------- the flat table (runs' metrics.json)

def find_metrics(paths: list[Path]) -> list[dict]:
    found = []
    for path in paths:
        files = [path] if path.is_file() else sorted(path.rglob("metrics.json"))
        found.extend(json.loads(file.read_text()) for file in files)
    return found


def method_of(metrics: dict) -> str:
    name = METHOD_NAMES.get(metrics["controller"], metrics["controller"])
    ground_truth = []
    if metrics.get("perception") == "gt":
        ground_truth.append("Detections")
    if metrics.get("navigation") == "gt":
        ground_truth.append("Nav")
    return f"{name} with GT {' and '.join(ground_truth)}" if ground_truth else name


def _cell(value: float | None, percent: bool = False) -> str:
    if value is None:
        return "-"
    return f"{100 * value:.2f}%" if percent else f"{value:.3f}" if value < 10 else f"{value:.1f}"


def table(runs: list[dict]) -> str:
    """Markdown: one row per method (and split), IQA and VSP side by side."""
    rows: dict[tuple[str, str], dict[str, dict]] = defaultdict(dict)
    for metrics in runs:
        rows[(method_of(metrics), metrics["split"])][metrics["task"]] = metrics
    lines = [
        "| method | split | IQA accuracy | IQA length | IQA SSPL | VSP success | VSP length | VSP SSPL | episodes (IQA/VSP) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for (method, split), by_task in sorted(rows.items()):
        iqa, vsp = by_task.get("iqa", {}), by_task.get("vsp", {})
        lines.append(
            f"| {method} | {split} | {_cell(iqa.get('accuracy'), True)} | {_cell(iqa.get('episode_length'))} | "
            f"{_cell(iqa.get('sspl'))} | {_cell(vsp.get('success'), True)} | {_cell(vsp.get('episode_length'))} | "
            f"{_cell(vsp.get('sspl'))} | {iqa.get('episodes', '-')}/{vsp.get('episodes', '-')} |"
        )
    return "\n".join(lines)


# ---------------------------------------------------------------- runs

def level_of(perception: str | None, navigation: str | None) -> str:
    """Table 1's level of ground truth of a (perception, navigation) pair; the halves of
    learned perception (learned_masks, learned_depth) are levels of their own."""
    if perception == "gt":
        return "gt_det_nav" if navigation == "gt" else "gt_det"
    level = perception if perception in ("learned_masks", "learned_depth") else "learned"
    return f"{level}_gt_nav" if navigation == "gt" else level


LEVEL_LABELS = {**LEVEL_NAMES, "learned_gt_nav": "learned detections, GT Nav",
                "learned_masks": "learned masks, GT depth", "learned_depth": "GT masks, learned depth",
                "learned_masks_gt_nav": "learned masks, GT depth and Nav",
                "learned_depth_gt_nav": "GT masks, learned depth, GT Nav"}


@dataclass
class Run:
    """One run directory: complete, failed (failed.json) or partial (episodes.partial.jsonl)."""

    path: Path
    status: str
    task: str | None
    controller: str | None
    perception: str | None
    navigation: str | None
    split: str | None
    episodes: int | None  # episodes run (complete) or planned (failed, partial)
    metrics: dict | None = None
    rows: list[dict] | None = None
    error: str | None = None
    done: int = 0  # episodes a partial run has finished
    appearance: str | None = None
    shadows: list[Run] = field(default_factory=list)  # other runs of the same cell, not shown

    @property
    def level(self) -> str | None:
        return None if self.controller in LEVEL_FREE else level_of(self.perception, self.navigation)

    @property
    def cell(self) -> tuple:
        return self.task, self.split, self.controller, self.level

    @property
    def label(self) -> str:
        name = METHOD_NAMES.get(str(self.controller), str(self.controller))
        return name if self.level is None else f"{name} ({LEVEL_LABELS[self.level]})"


def _read_json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None


def _jsonl(path: Path, skip_header: bool = False) -> list[dict]:
    rows = []
    for number, line in enumerate(path.read_text().splitlines()):
        if not line.strip() or (skip_header and number == 0):
            continue
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            continue  # a line cut short by an interrupted run
    return rows


def _hydra_config(run_dir: Path) -> dict[str, Any]:
    """What .hydra/ says of a run (choices, split, planned episodes, appearance); {} without it."""
    from omegaconf import OmegaConf

    found: dict[str, Any] = {}
    # No or an unreadable .hydra/: the run says less about itself.
    with contextlib.suppress(Exception):
        hydra = OmegaConf.load(run_dir / ".hydra" / "hydra.yaml")
        found.update(OmegaConf.to_container(hydra.hydra.runtime.choices))
    with contextlib.suppress(Exception):
        config = OmegaConf.load(run_dir / ".hydra" / "config.yaml")
        found["split"] = OmegaConf.select(config, "split")
        found["episodes"] = OmegaConf.select(config, "eval.episodes")
        found["appearance"] = OmegaConf.select(config, "simulator.appearance")
    return found


def load_run(run_dir: Path) -> Run | None:
    """The run in `run_dir`, or None when it holds none."""
    config = _hydra_config(run_dir)
    failed, metrics_path, partial = (run_dir / "failed.json", run_dir / "metrics.json",
                                     run_dir / "episodes.partial.jsonl")
    if failed.is_file():
        record = _read_json(failed) or {}
        return Run(run_dir, "failed", record.get("task") or config.get("task"),
                   record.get("controller") or config.get("controller"),
                   record.get("perception") or config.get("perception"),
                   record.get("navigation") or config.get("navigation"),
                   record.get("split") or config.get("split"), record.get("episodes") or config.get("episodes"),
                   error=str(record.get("error", "(unreadable failed.json)")), appearance=config.get("appearance"))
    if metrics_path.is_file():
        metrics = _read_json(metrics_path)
        if not isinstance(metrics, dict) or "task" not in metrics:
            return None
        episodes_path = run_dir / "episodes.jsonl"
        rows = _jsonl(episodes_path) if episodes_path.is_file() else None
        return Run(run_dir, "complete", metrics["task"], metrics.get("controller"), metrics.get("perception"),
                   metrics.get("navigation"), metrics.get("split"), metrics.get("episodes"), metrics=metrics,
                   rows=rows, appearance=config.get("appearance"))
    if partial.is_file() and config.get("task"):
        return Run(run_dir, "partial", config.get("task"), config.get("controller"), config.get("perception"),
                   config.get("navigation"), config.get("split"), config.get("episodes"),
                   done=len(_jsonl(partial, skip_header=True)), appearance=config.get("appearance"))
    return None


def _run_dirs(path: Path) -> list[Path]:
    if path.is_file():
        return [path.parent] if path.name in ("metrics.json", "failed.json", "episodes.partial.jsonl") else []
    found = {file.parent for name in ("metrics.json", "failed.json", "episodes.partial.jsonl")
             for file in path.rglob(name)}
    return sorted(found)


def find_runs(paths: Sequence[Path]) -> list[Run]:
    """Every run below `paths`, in the order given (each path's runs sorted)."""
    runs, seen = [], set()
    for path in paths:
        for run_dir in _run_dirs(path):
            if run_dir.resolve() in seen:
                continue
            seen.add(run_dir.resolve())
            run = load_run(run_dir)
            if run is not None:
                runs.append(run)
    return runs


def _episode_key(row: dict) -> tuple:
    return row.get("scene"), row.get("seed"), row.get("question", row.get("task"))


def check_comparable(runs: Iterable[Run]) -> None:
    """A ReportError naming two runs of one task and split over different episodes."""
    by_set: dict[tuple, dict[Any, Run]] = defaultdict(dict)
    for run in runs:
        if run.status != "complete":
            continue
        signature = frozenset(map(_episode_key, run.rows)) if run.rows is not None else None
        key = (run.task, run.split)
        by_set[key].setdefault(("count", run.episodes), run)
        if signature is not None:
            by_set[key].setdefault(("episodes", signature), run)
    for (task, split), groups in sorted(by_set.items(), key=str):
        counts = [run for kind, run in groups.items() if kind[0] == "count"]
        sets = [run for kind, run in groups.items() if kind[0] == "episodes"]
        for clash in (counts, sets):
            if len(clash) > 1:
                first, second = clash[0], clash[1]
                raise ReportError(
                    f"runs of {task} on {split} rooms cover different episodes ({first.episodes} in {first.path}, "
                    f"{second.episodes} in {second.path}): they cannot be compared; report them separately")


def assign_cells(runs: Sequence[Run]) -> dict[tuple, Run]:
    """One run per cell: the last one given; the others are kept in its `shadows`."""
    cells: dict[tuple, Run] = {}
    for run in runs:
        if run.task is None:
            continue
        previous = cells.get(run.cell)
        if previous is not None:
            run.shadows = [*previous.shadows, previous]
            previous.shadows = []
        cells[run.cell] = run
    return cells


# ---------------------------------------------------------------- statistics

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
        b = baseline.astype(float) if (task == "iqa" and baseline is not None) else np.zeros(n)
        with np.errstate(divide="ignore", invalid="ignore"):
            b_samples = b[index].mean(axis=1)
            sspl_samples = (success[index].mean(axis=1) - b_samples) / (1 - b_samples) * spl_samples
        b_mean = b.mean()
        if b_mean < 1:
            sspl = estimate((success.mean() - b_mean) / (1 - b_mean) * efficiency.mean(), sspl_samples)
    return Stats(n, score, mean_length, spl, sspl)


def _column(rows: list[dict], key: str) -> np.ndarray | None:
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
    stats = bootstrap_stats(_column(rows, "success"), _column(rows, "length"), _column(rows, "shortest_path_length"),
                            _column(rows, "baseline_success"), run.task, resamples, seed)
    if run.task == "iqa":
        stats.by_type = by_question_type(rows, "success", resamples, seed)
    return stats


def derived_stats(kind: str, source: Run, resamples: int = RESAMPLES, seed: int = 0) -> Stats | None:
    """The planner with global information ("oracle") or Language Only ("language_only") read
    from a run's reference columns: each episode's l_i, the reference's and the baseline's success."""
    rows = source.rows or []
    shortest, baseline = _column(rows, "shortest_path_length"), _column(rows, "baseline_success")
    success = _column(rows, "reference_success" if kind == "oracle" else "baseline_success")
    if not rows or shortest is None or success is None:
        return None
    length = shortest if kind == "oracle" else np.zeros(len(rows))
    stats = bootstrap_stats(success, length, shortest, baseline, source.task, resamples, seed)
    stats.derived_from = source.path
    if source.task == "iqa":
        stats.by_type = by_question_type(rows, "reference_success" if kind == "oracle" else "baseline_success",
                                         resamples, seed)
    return stats


def question_type(row: dict) -> str | None:
    from hiprl.tasks.iqa import parse_question

    try:
        return parse_question(row["question"]).type
    except (KeyError, ValueError):
        return None


def by_question_type(rows: list[dict], key: str, resamples: int = RESAMPLES,
                     seed: int = 0) -> dict[str, tuple[int, Estimate]]:
    """Accuracy (of `key`) per IQUAD question type: (episodes, estimate with interval)."""
    grouped: dict[str, list[float]] = defaultdict(list)
    for row in rows:
        kind = question_type(row)
        if kind is not None:
            grouped[kind].append(float(bool(row.get(key))))
    result = {}
    for kind in QUESTION_TYPES:
        if grouped[kind]:
            values = np.array(grouped[kind])
            result[kind] = (len(values), bootstrap_stats(values, np.zeros(len(values)), None, None, "iqa",
                                                         resamples, seed).score)
    return result


def paired_difference(a: Run, b: Run, resamples: int = RESAMPLES, seed: int = 0) -> dict[str, Any] | None:
    """a minus b on their shared episodes: score and length, with paired bootstrap intervals,
    and the episodes only one of them solved."""
    if not a.rows or not b.rows:
        return None
    b_rows = {_episode_key(row): row for row in b.rows}
    pairs = [(row, b_rows[_episode_key(row)]) for row in a.rows if _episode_key(row) in b_rows]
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


# ---------------------------------------------------------------- formatting

def _number(estimate: Estimate, digits: int, scale: float = 1.0, unit: str = "") -> str:
    """`value [low, high]`, each times `scale` and followed by `unit` (n/a without a value)."""
    if estimate.value is None:
        return "n/a"
    text = f"{scale * estimate.value:.{digits}f}{unit}"
    if estimate.low is not None:
        text += f" [{scale * estimate.low:.{digits}f}, {scale * estimate.high:.{digits}f}]"
    return text


def _percent(estimate: Estimate, digits: int = 1) -> str:
    return _number(estimate, digits, scale=100, unit="%")


def _signed(estimate: Estimate, percent: bool) -> str:
    scale, unit, digits = (100, " pt", 1) if percent else (1, "", 1)
    text = f"{scale * estimate.value:+.{digits}f}{unit}"
    if estimate.low is not None:
        text += f" [{scale * estimate.low:+.{digits}f}, {scale * estimate.high:+.{digits}f}]"
    return text


def _paper(value: float | None, kind: str) -> str:
    if value is None:
        return "—"
    return f"{100 * value:.2f}%" if kind == "score" else f"{value:.1f}" if kind == "length" else f"{value:.3f}"


class Report:
    """The report's model: cells of runs, their statistics, the notes the text will need."""

    def __init__(self, runs: Sequence[Run], curves: Sequence[tuple[Any, dict]] = (), resamples: int = RESAMPLES,
                 seed: int = 0):
        self.runs = list(runs)
        self.curves = list(curves)
        self.resamples, self.seed = resamples, seed
        self.cells = assign_cells(self.runs)
        self.stats: dict[tuple, Stats | None] = {cell: run_stats(run, resamples, seed) for cell, run in self.cells.items()}
        self.footnotes: list[str] = []

    # a cell: its run and stats, or what stands in their place
    def lookup(self, task: str, split: str, method: str, level: str | None) -> tuple[Run | None, Stats | None]:
        cell = (task, split, method, None if method in LEVEL_FREE else level)
        run = self.cells.get(cell)
        stats = self.stats.get(cell)
        if stats is None and method in LEVEL_FREE and (run is None or run.status != "complete"):
            source = self.reference_source(task, split)
            if source is not None:
                stats = derived_stats(method, source, self.resamples, self.seed)
        return run, stats

    def reference_source(self, task: str, split: str) -> Run | None:
        """The run of (task, split) whose reference columns stand in for a missing oracle or
        Language Only run: the one most other runs name as their eval.reference_from (the
        reference they share), else the last one given."""
        candidates = [run for run in self.cells.values()
                      if (run.task, run.split, run.status) == (task, split, "complete") and run.rows
                      and all(key in run.rows[0] for key in REFERENCE_COLUMNS)]
        if not candidates:
            return None
        cited: dict[Path, int] = defaultdict(int)
        for run in self.cells.values():
            reference = (run.metrics or {}).get("reference_from")
            if reference:
                cited[Path(reference).resolve()] += 1
        return max(reversed(candidates), key=lambda run: cited.get(run.path.resolve(), 0))

    def footnote(self, text: str) -> str:
        if text not in self.footnotes:
            self.footnotes.append(text)
        return f"<sup>{self.footnotes.index(text) + 1}</sup>"

    def status_cell(self, run: Run | None, stats: Stats | None) -> str:
        """The episodes column: n, or why there are no numbers."""
        if stats is not None:
            mark = ""
            if stats.derived_from is not None:
                mark = "†" + self.footnote(f"† read from the reference columns of `{stats.derived_from}` "
                                           f"(every episode's l_i and the baseline's success), not a run of its own")
            elif run is not None and not run.rows:
                mark = self.footnote(f"`{run.path}` has no episodes.jsonl: metrics.json's numbers, no interval")
            return f"{stats.n}{mark}"
        if run is None:
            return "no run"
        if run.status == "failed":
            return "failed" + self.footnote(f"`{run.path}` failed: {run.error}")
        if run.status == "partial":
            return f"partial: {run.done} of {run.episodes}" + self.footnote(
                f"`{run.path}` is partly run (episodes.partial.jsonl); the same command resumes it")
        return "no numbers"

    def metric_cells(self, task: str, split: str, method: str, level: str | None,
                     paper: tuple[float, float, float] | None, not_here: str | None = None) -> list[str]:
        """n, score, paper, length, paper, SSPL, paper."""
        papers = [_paper(None if paper is None else paper[i], kind) for i, kind in
                  enumerate(("score", "length", "sspl"))]
        if not_here is not None:
            return [not_here, "—", papers[0], "—", papers[1], "—", papers[2]]
        run, stats = self.lookup(task, split, method, level)
        status = self.status_cell(run, stats)
        if stats is None:
            return [status, "—", papers[0], "—", papers[1], "—", papers[2]]
        return [status, _percent(stats.score), papers[0], _number(stats.length, 1), papers[1],
                _number(stats.sspl, 3), papers[2]]


def _row(cells: Iterable[str]) -> str:
    return "| " + " | ".join(cells) + " |"


TASK_COLUMNS = ("n", "{score}", "paper", "length", "paper", "SSPL", "paper")


def _header(groups: Sequence[tuple[str, str]]) -> list[str]:
    """Two header rows' worth in one: each column named with its group."""
    names = ["method"]
    for title, task in groups:
        names += [f"{title} {c.format(score=SCORE[task])}" if c in ("n", "{score}") else c for c in TASK_COLUMNS]
    return [_row(names), _row(["---"] + ["---:"] * (len(names) - 1))]


TABLE1_ROWS: tuple[tuple[str, str | None], ...] = (
    ("oracle", None),
    ("himn", "learned"), ("planner_only", "learned"), ("hiprl", "learned"),
    ("himn", "gt_det"), ("planner_only", "gt_det"), ("hiprl", "gt_det"),
    ("himn", "gt_det_nav"), ("planner_only", "gt_det_nav"), ("hiprl", "gt_det_nav"),
)
ROW_NAMES = {
    ("oracle", None): "Planner With Global Information (shortest-path estimate)",
    ("himn", "learned"): "HIMN (the paper's IQUAD state of the art)",
    ("planner_only", "learned"): "Planner Only",
    ("hiprl", "learned"): "HIP-RL",
    ("himn", "gt_det"): "HIMN with GT Detections",
    ("planner_only", "gt_det"): "Planner Only with GT Detections",
    ("hiprl", "gt_det"): "HIP-RL with GT Detections",
    ("himn", "gt_det_nav"): "HIMN with GT Detections and Nav",
    ("planner_only", "gt_det_nav"): "Planner Only with GT Detections and Nav",
    ("hiprl", "gt_det_nav"): "HIP-RL with GT Detections and Nav",
}


def table1(report: Report) -> list[str]:
    lines = _header([("IQA", "iqa"), ("VSP", "vsp")])
    for method, level in TABLE1_ROWS:
        cells = [ROW_NAMES[(method, level)]]
        for task in ("iqa", "vsp"):
            paper = TABLE1.get((method, level), {}).get(task)
            not_here = None
            if method == "himn":
                not_here = "not in hiprl" if paper is not None else "—"
            cells += report.metric_cells(task, "unseen", method, level, paper, not_here)
        lines.append(_row(cells))
    return lines


def table2(report: Report) -> list[str]:
    lines = []
    for task in ("iqa", "vsp"):
        lines += [f"**{TASK_NAMES[task]}**", ""]
        lines += _header([("unseen", task), ("seen", task)])
        for level, name in (("learned", "HIP-RL"), ("gt_det", "HIP-RL + GT Det")):
            cells = [name]
            for split in ("unseen", "seen"):
                cells += report.metric_cells(task, split, "hiprl", level, paper_value("hiprl", level, task, split))
            lines.append(_row(cells))
        lines.append("")
    return lines


COMPARISONS = (("hiprl", "planner_only"), ("hiprl", "learning_only"))


def differences(report: Report) -> list[str]:
    lines = [_row(["task", "rooms", "level", "comparison", "n", "Δ accuracy/success [95% CI]", "real?",
                   "won / lost", "Δ length [95% CI]"]), _row(["---"] * 4 + ["---:"] * 5)]
    found = 0
    for (task, split, method, level), run in sorted(report.cells.items(), key=str):
        for better, other in COMPARISONS:
            if method != better:
                continue
            rival = report.cells.get((task, split, other, level))
            if rival is None or run.status != "complete" or rival.status != "complete":
                continue
            diff = paired_difference(run, rival, report.resamples, report.seed)
            if diff is None:
                continue
            found += 1
            real = "yes" if diff["score"].low is not None and (diff["score"].low > 0 or diff["score"].high < 0) else "no"
            lines.append(_row([TASK_NAMES[task], split, LEVEL_LABELS.get(level or "", "-"),
                               f"{METHOD_NAMES[better]} − {METHOD_NAMES[other]}", str(diff["n"]),
                               _signed(diff["score"], True), real, f"{diff['wins']} / {diff['losses']}",
                               _signed(diff["length"], False)]))
    return lines if found else [("No pair of runs to compare (HIP-RL with Planner Only or Learning Only "
                                "on the same episodes).")]


def question_types(report: Report) -> tuple[list[str], list[tuple[str, dict[str, tuple[int, Estimate]]]]]:
    """The by-type table's lines, and the unseen rows' (name, by type) for the figure."""
    lines = [_row(["method", "rooms", "n", *QUESTION_TYPES]), _row(["---", "---"] + ["---:"] * 4)]
    cells = [cell for cell in report.cells if cell[0] == "iqa"]
    for split in {cell[1] for cell in cells}:
        if ("iqa", split, "language_only", None) not in report.cells:
            cells.append(("iqa", split, "language_only", None))  # read from the reference columns
    cells.sort(key=lambda c: (c[1] != "unseen", str(c[1]), _method_order(c[2]), _level_order(c[3])))
    series = []
    for _, split, method, level in cells:
        _, stats = report.lookup("iqa", split, method, level)
        if stats is None or not stats.by_type:
            continue
        name = METHOD_NAMES.get(method, method) + ("" if level is None else f" ({LEVEL_LABELS[level]})")
        name += " †" if stats.derived_from is not None else ""
        row = [name, str(split), str(stats.n)]
        for kind in QUESTION_TYPES:
            count, estimate = stats.by_type.get(kind, (0, Estimate(None)))
            row.append(f"{_percent(estimate)} (n={count})" if count else "no questions")
        lines.append(_row(row))
        if split == "unseen":
            series.append((name, stats.by_type))
    return (lines if len(lines) > 2 else ["No IQA run with episodes.jsonl."]), series


def _method_order(method: str) -> int:
    order = ("oracle", "learning_only", "planner_only", "hiprl", "language_only")
    return order.index(method) if method in order else len(order)


def _level_order(level: str | None) -> int:
    order = (None, "learned", "gt_det", "gt_det_nav", "learned_gt_nav")
    return order.index(level) if level in order else len(order)


def runs_list(report: Report) -> list[str]:
    lines = [_row(["run", "task", "method", "rooms", "status", "episodes", "look", "reference from"]),
             _row(["---"] * 8)]
    shown = {id(run) for run in report.cells.values()}
    for run in report.runs:
        status = run.status if id(run) in shown else f"{run.status}, not shown (a later run fills its cell)"
        if run.status == "partial":
            status += f" ({run.done} of {run.episodes})"
        if run.status == "failed":
            status += f": {run.error}"
        reference = (run.metrics or {}).get("reference_from") or "-"
        lines.append(_row([f"`{run.path}`", TASK_NAMES.get(str(run.task), str(run.task)), run.label, str(run.split),
                           status, str(run.episodes), run.appearance or "not recorded", f"`{reference}`"
                           if reference != "-" else "-"]))
    return lines


# ---------------------------------------------------------------- figures

def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot

    return pyplot


BAR_LEVELS = ("learned", "gt_det", "gt_det_nav")


def bar_chart(report: Report, out: Path) -> Path:
    """Accuracy (IQA) and success (VSP) per method, a bar per level of ground truth, 95% intervals,
    the paper's values as black diamonds; a missing bar says why."""
    from hiprl.runner.paper import BAR_METHODS

    plt = _pyplot()
    figure, axes = plt.subplots(1, 2, figsize=(12, 5.2), layout="constrained", sharey=True)
    width = 0.26
    for axis, task in zip(axes, ("iqa", "vsp"), strict=True):
        for position, method in enumerate(BAR_METHODS):
            levels = bar_levels(report, task, method)
            for offset, level in enumerate(levels):
                x = position + (offset - (len(levels) - 1) / 2) * width
                run, stats = report.lookup(task, "unseen", method, level)
                colour = "C7" if level is None else f"C{BAR_LEVELS.index(level)}"
                if stats is not None and stats.score.value is not None:
                    value = stats.score.value
                    errors = None
                    if stats.score.low is not None:
                        errors = [[value - stats.score.low], [stats.score.high - value]]
                    axis.bar(x, value, width * 0.92, color=colour, yerr=errors, capsize=3,
                             hatch="//" if stats.derived_from is not None else None, edgecolor="white")
                    top = stats.score.high if stats.score.high is not None else value
                    axis.text(x, top + 0.01, f"{100 * value:.0f}", ha="center", va="bottom", fontsize=7)
                else:
                    why = "no run" if run is None else run.status
                    axis.text(x, 0.01, why, rotation=90, ha="center", va="bottom", fontsize=7, color="grey")
                paper = paper_value(method, level, task)
                if paper is not None:
                    axis.plot(x, paper[0], "kD", markersize=5)
        axis.set_xticks(range(len(BAR_METHODS)), [METHOD_NAMES[m] for m in BAR_METHODS])
        axis.set(title=f"{TASK_NAMES[task]} (unseen rooms): {SCORE[task]}", ylim=(0, 1.08),
                 xlim=(-0.6, len(BAR_METHODS) - 0.4))
        axis.grid(axis="y", alpha=0.3)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Patch(color=f"C{i}", label=LEVEL_LABELS[level]) for i, level in enumerate(BAR_LEVELS)]
    handles += [Patch(color="C7", label="Language Only (no perception)"),
                Patch(facecolor="white", edgecolor="grey", hatch="//", label="† from reference columns"),
                Line2D([], [], color="k", marker="D", linestyle="", label="paper (Table 1)")]
    figure.legend(handles=handles, fontsize=8, loc="outside lower center", ncols=len(handles))
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=120)
    plt.close(figure)
    return out


def bar_levels(report: Report, task: str, method: str) -> tuple[str | None, ...]:
    """The bars a method has in the bar chart: one for Language Only; Learning Only's at the
    paper's level (learned detections) and wherever it has a run; the others' at every level."""
    if method in LEVEL_FREE:
        return (None,)
    if method == "learning_only":
        return tuple(level for level in BAR_LEVELS
                     if level == "learned" or (task, "unseen", method, level) in report.cells)
    return BAR_LEVELS


def bar_table(report: Report) -> list[str]:
    """The bar chart's numbers: a row per bar, IQA and VSP side by side."""
    from hiprl.runner.paper import BAR_METHODS

    lines = [_row(["method", "IQA n", "IQA accuracy", "paper", "VSP n", "VSP success", "paper"]),
             _row(["---"] + ["---:"] * 6)]
    for method in BAR_METHODS:
        for level in dict.fromkeys(bar_levels(report, "iqa", method) + bar_levels(report, "vsp", method)):
            name = METHOD_NAMES[method] + ("" if level is None else f" ({LEVEL_LABELS[level]})")
            cells = [name]
            for task in ("iqa", "vsp"):
                paper = paper_value(method, level, task)
                cells += report.metric_cells(task, "unseen", method, level, paper)[:3]
            lines.append(_row(cells))
    return lines


def question_type_figure(series: list[tuple[str, dict[str, tuple[int, Estimate]]]], out: Path) -> Path:
    plt = _pyplot()
    figure, axis = plt.subplots(figsize=(max(7, 1.6 * len(series) + 4), 4.5), constrained_layout=True)
    width = 0.8 / max(len(series), 1)
    for index, (name, by_type) in enumerate(series):
        for position, kind in enumerate(QUESTION_TYPES):
            _count, estimate = by_type.get(kind, (0, Estimate(None)))
            if estimate.value is None:
                continue
            x = position + (index - (len(series) - 1) / 2) * width
            errors = None if estimate.low is None else [[estimate.value - estimate.low], [estimate.high - estimate.value]]
            axis.bar(x, estimate.value, width * 0.92, color=f"C{index}", yerr=errors, capsize=2,
                     label=name if position == 0 else None)
    axis.set_xticks(range(len(QUESTION_TYPES)), QUESTION_TYPES)
    axis.set(ylim=(0, 1.05), ylabel="accuracy", title="IQA accuracy by question type (unseen rooms, 95% CI)")
    axis.grid(axis="y", alpha=0.3)
    axis.legend(fontsize=7, loc="lower right")
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=120)
    plt.close(figure)
    return out


# ---------------------------------------------------------------- learning curves

def find_curves(paths: Sequence[Path]) -> list[tuple[Any, dict]]:
    """(Curve, {"task", "controller", "path"}) of every training curve below `paths`: each
    learning_curve.csv (task and controller from its run's .hydra/), and each other CSV with
    a learning curve's columns (task and controller from its name: `iqa_...`, `..._learning_only_...`)."""
    from hiprl.runner.figures import Curve

    files = []
    for path in paths:
        files += [path] if path.is_file() and path.suffix == ".csv" else sorted(path.rglob("*.csv")) if path.is_dir() else []
    curves = []
    for file in files:
        try:
            with open(file, newline="") as stream:
                header = next(csv.reader(stream), [])
        except OSError:
            continue
        if not all(column in header for column in CURVE_COLUMNS):
            continue
        config = _hydra_config(file.parent) if file.name == "learning_curve.csv" else {}
        name = file.parent.name if file.name == "learning_curve.csv" else file.stem
        task = config.get("task") or next((t for t in SCORE if name.startswith(t) or f"_{t}" in name), None)
        controller = config.get("controller") or ("learning_only" if "learning_only" in name else "hiprl")
        if task is None:
            continue
        try:
            curve = Curve.read(file, name=f"{METHOD_NAMES.get(controller, controller)}: {name}")
        except (ValueError, KeyError):
            continue
        curves.append((curve, {"task": task, "controller": controller, "path": file,
                               "perception": config.get("perception")}))
    return curves


def planner_level(report: Report, task: str) -> tuple[str, float] | None:
    """Planner Only's level for the training curves: on training episodes if run, else unseen."""
    for split in ("train", "unseen"):
        for level in ("gt_det", "learned", "gt_det_nav"):
            _run, stats = report.lookup(task, split, "planner_only", level)
            if stats is not None and stats.score.value is not None:
                rooms = "training episodes" if split == "train" else "unseen rooms"
                return f"Planner Only ({LEVEL_LABELS[level]}, {stats.n} {rooms})", stats.score.value
    return None


def learning_speed(report: Report, figures_dir: Path) -> tuple[list[str], list[Path]]:
    from hiprl.runner.figures import learning_curve_figure

    lines, written = [], []
    smooth = 10
    for task in ("iqa", "vsp"):
        chosen = [(curve, info) for curve, info in report.curves
                  if info["task"] == task and info["controller"] in ("hiprl", "learning_only")]
        level = planner_level(report, task)
        if not chosen:
            lines += ["", (f"- {TASK_NAMES[task]}: no training curve found (a training run writes learning_curve.csv: "
                      f"`python -m hiprl mode=train task={task} controller=hiprl`, and `controller=learning_only`).")]
            continue
        if not any(info["controller"] == "learning_only" for _, info in chosen):
            lines += ["", f"- {TASK_NAMES[task]}: no Learning Only curve found (it has not been trained)."]
        out = learning_curve_figure([curve for curve, _ in chosen], figures_dir / f"learning_speed_{task}.png",
                                    dict([level]) if level else {}, SCORE[task], smooth,
                                    f"{TASK_NAMES[task]}: training {SCORE[task]} against hierarchical steps",
                                    marks=LEARNING_MARKS, extend_to_marks=True)
        written.append(out)
        lines += ["", f"![{TASK_NAMES[task]} learning speed](figures/{out.name})", "",
                  _row(["curve", "file", "hierarchical steps", f"final {SCORE[task]} (last {smooth} rows)",
                        f"reaches {level[0] if level else 'Planner Only'}" + (f" ({100 * level[1]:.1f}%)" if level else "")]),
                  _row(["---", "---", "---:", "---:", "---:"])]
        for curve, info in chosen:
            final = float(np.nanmean(curve.score[-smooth:]))
            reach = "no level" if level is None else curve.first_reaching(level[1], smooth)
            reach_text = reach if isinstance(reach, str) else (f"{reach:,} steps" if reach is not None else "not yet")
            lines.append(_row([curve.name, f"`{info['path']}`", f"{int(curve.steps[-1]):,}", f"{100 * final:.1f}%",
                               reach_text]))
    return lines, written


# ---------------------------------------------------------------- the report

def write_report(paths: Sequence[Path], out_dir: Path, resamples: int = RESAMPLES, seed: int = 0) -> Path:
    """Write out_dir/report.md and out_dir/figures/*.png; a ReportError when there is nothing to
    report or the runs cannot be compared."""
    runs = find_runs(paths)
    curves = find_curves(paths)
    if not runs and not curves:
        raise ReportError(f"no runs under {', '.join(map(str, paths))} (no metrics.json, failed.json, "
                          f"episodes.partial.jsonl or learning_curve.csv)")
    check_comparable(runs)
    report = Report(runs, curves, resamples, seed)
    figures_dir = out_dir / "figures"
    figures_dir.mkdir(parents=True, exist_ok=True)
    counts = defaultdict(int)
    for run in runs:
        counts[run.status] += 1
    lines = [
        "# HIP-RL: our runs beside the paper's numbers", "",
        (f"From {', '.join(f'`{p}`' for p in paths)}: {len(runs)} runs "
        f"({', '.join(f'{n} {status}' for status, n in sorted(counts.items())) or 'none'}), "
        f"{len(curves)} training curves."), "",
        (f"Each number of ours has its episode count (n) and a 95% confidence interval in brackets: percentile "
        f"bootstrap over episodes, {resamples} resamples, seed {seed}. Two numbers whose intervals overlap widely "
        f"may not differ at all; the paired comparisons below say which differences are real. The paper's "
        f"numbers come from its Table 1 and Table 2 (our rooms are our simulator's, not AI2-THOR's: compare "
        f"shapes, not digits). A cell with no run says so. Episode lengths count every primitive action."), "",
        "## Table 1: levels of ground truth, unseen rooms", "",
        ("The paper's EQA columns have no counterpart here (EQA is not yet a task of hiprl), nor its HIMN rows. "
        "The paper's planner with global information has 100% and SSPL 1 by definition; ours is the oracle "
        "controller as run, whose path lengths are every run's l_i."), "",
        *table1(report), "",
        "## Table 2: seen and unseen rooms (HIP-RL)", "",
        *table2(report),
        "## Which differences are real", "",
        ("Paired bootstrap over the episodes both runs share: the difference of the means, its 95% interval, "
        "and whether the interval excludes zero."), "",
        *differences(report), "",
    ]
    bar = bar_chart(report, figures_dir / "bar_chart.png")
    lines += ["## Accuracy and success per method (the paper's bar chart)", "",
              f"![bar chart](figures/{bar.name})", "", *bar_table(report), "",
              ("Unseen rooms; a bar per level of ground truth with its 95% interval; black diamonds are the paper's "
              "Table 1 values (its bar chart's own values for Learning Only and Language Only are not in its "
              "source). Language Only never moves, so one bar; hatched bars are read from reference columns (†)."), ""]
    speed_lines, _ = learning_speed(report, figures_dir)
    lines += ["## Learning speed", "",
              ("Training curves (trailing mean of 10 rows; raw rows faint) against hierarchical steps; the dashed "
              "line is Planner Only's level, the dotted lines the paper's marks (26,000 steps: HIP-RL matches "
              "HIMN's final IQA accuracy; 120,000: converged)."), "", *speed_lines, ""]
    type_lines, series = question_types(report)
    lines += ["## IQA accuracy by question type", "", *type_lines, ""]
    if series:
        figure = question_type_figure(series, figures_dir / "iqa_question_types.png")
        lines += [f"![IQA by question type](figures/{figure.name})", ""]
    lines += ["## Runs", "", *runs_list(report), ""]
    others = [run for run in report.cells.values() if run.controller not in ("oracle", "language_only", "planner_only",
                                                                               "hiprl", "learning_only")]
    if others:
        lines += ["Runs of controllers the paper does not have (flat table):", "",
                  table([run.metrics for run in others if run.metrics]), ""]
    if report.footnotes:
        lines += ["## Notes", "", *(f"{i + 1}. {text}" for i, text in enumerate(report.footnotes)), ""]
    mismatches = _metrics_mismatches(report)
    if mismatches:
        lines += ["## Checks", "", *mismatches, ""]
    out = out_dir / "report.md"
    out.write_text("\n".join(lines))
    return out


def _metrics_mismatches(report: Report) -> list[str]:
    """Runs whose metrics.json disagrees with what their episodes.jsonl gives, and runs of one
    test set whose l_i differ (their SPL and SSPL were measured against different references)."""
    lines = []
    shortest: dict[tuple, dict[Path, float]] = defaultdict(dict)
    for run in report.cells.values():
        if run.status == "complete" and run.rows:
            values = _column(run.rows, "shortest_path_length")
            if values is not None:
                shortest[(run.task, run.split)][run.path] = float(values.mean())
    for (task, split), by_run in sorted(shortest.items(), key=str):
        if max(by_run.values()) - min(by_run.values()) > 1e-9:
            listed = ", ".join(f"`{path}` {value:.1f}" for path, value in by_run.items())
            lines.append(f"- {TASK_NAMES.get(str(task), task)} on {split} rooms: the runs' mean l_i differ ({listed}): "
                         f"their references were run apart (another planner or look), so SPL and SSPL compare "
                         f"only among runs that share one.")
    for cell, run in report.cells.items():
        stats = report.stats.get(cell)
        if stats is None or not run.rows or not run.metrics:
            continue
        stored = run.metrics.get(SCORE[run.task])
        if stored is not None and abs(stored - stats.score.value) > 1e-9:
            lines.append(f"- `{run.path}`: metrics.json gives {SCORE[run.task]} {stored:.4f}, its episodes.jsonl "
                         f"{stats.score.value:.4f} (the report uses the episodes).")
    return lines


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Lay out runs as the paper's tables and figures: OUT/report.md "
                                                 "and OUT/figures/*.png.")
    parser.add_argument("paths", nargs="+", type=Path,
                        help="run directories, sweep directories, metrics.json files or learning-curve CSVs")
    parser.add_argument("--out", type=Path, help="directory for report.md and figures/ (default: the first path)")
    parser.add_argument("--resamples", type=int, default=RESAMPLES, help="bootstrap resamples (default 1000)")
    parser.add_argument("--seed", type=int, default=0, help="bootstrap seed")
    args = parser.parse_args(argv)
    missing = [str(path) for path in args.paths if not path.exists()]
    try:
        if missing:
            raise ReportError(f"no such file or directory: {', '.join(missing)}")
        out_dir = args.out or (args.paths[0] if args.paths[0].is_dir() else args.paths[0].parent)
        out = write_report(args.paths, out_dir, args.resamples, args.seed)
    except ReportError as error:
        print(f"hiprl: error: {error}", file=sys.stderr)
        sys.exit(2)
    figures = sorted((out.parent / "figures").glob("*.png"))
    print(f"report: {out} ({len(figures)} figures in {out.parent / 'figures'})")


if __name__ == "__main__":
    main()
