"""The report's markdown: `Report` (cells, statistics, footnotes), the paper's Table 1 and 2,
paired differences, question types and the list of runs."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from hiprl.runner.paper import TABLE1, paper_value
from hiprl.runner.report.runs import (
    LEVEL_FREE,
    LEVEL_LABELS,
    METHOD_NAMES,
    SCORE,
    TASK_NAMES,
    Run,
    assign_cells,
)
from hiprl.runner.report.statistics import (
    QUESTION_TYPES,
    RESAMPLES,
    Estimate,
    Stats,
    derived_stats,
    paired_difference,
    run_stats,
)

REFERENCE_COLUMNS = ("reference_success", "shortest_path_length", "baseline_success")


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


def md_row(cells: Iterable[str]) -> str:
    return "| " + " | ".join(cells) + " |"


TASK_COLUMNS = ("n", "{score}", "paper", "length", "paper", "SSPL", "paper")


def _header(groups: Sequence[tuple[str, str]]) -> list[str]:
    """Two header rows' worth in one: each column named with its group."""
    names = ["method"]
    for title, task in groups:
        names += [f"{title} {c.format(score=SCORE[task])}" if c in ("n", "{score}") else c for c in TASK_COLUMNS]
    return [md_row(names), md_row(["---"] + ["---:"] * (len(names) - 1))]


TABLE1_ROWS: tuple[tuple[str, str | None], ...] = (
    ("oracle", None),
    ("himn", "learned"), ("nmc", "learned"), ("planner_only", "learned"), ("hiprl", "learned"),
    ("himn", "gt_det"), ("planner_only", "gt_det"), ("hiprl", "gt_det"),
    ("himn", "gt_det_nav"), ("planner_only", "gt_det_nav"), ("hiprl", "gt_det_nav"),
)
ROW_NAMES = {
    ("oracle", None): "Planner With Global Information (shortest-path estimate)",
    ("himn", "learned"): "HIMN (the paper's IQUAD state of the art)",
    ("nmc", "learned"): "NMC (the paper's EQA state of the art)",
    ("planner_only", "learned"): "Planner Only",
    ("hiprl", "learned"): "HIP-RL",
    ("himn", "gt_det"): "HIMN with GT Detections",
    ("planner_only", "gt_det"): "Planner Only with GT Detections",
    ("hiprl", "gt_det"): "HIP-RL with GT Detections",
    ("himn", "gt_det_nav"): "HIMN with GT Detections and Nav",
    ("planner_only", "gt_det_nav"): "Planner Only with GT Detections and Nav",
    ("hiprl", "gt_det_nav"): "HIP-RL with GT Detections and Nav",
}


NOT_REIMPLEMENTED = ("himn", "nmc")  # the paper's state-of-the-art rows: its numbers, no runs of ours


def table1(report: Report, tasks: Sequence[str] = ("iqa", "vsp")) -> list[str]:
    """Table 1's rows for these tasks' columns; a state-of-the-art row the paper gives none of
    them is left out."""
    lines = _header([(TASK_NAMES[task], task) for task in tasks])
    for method, level in TABLE1_ROWS:
        papers = {task: TABLE1.get((method, level), {}).get(task) for task in tasks}
        if method in NOT_REIMPLEMENTED and not any(papers.values()):
            continue
        cells = [ROW_NAMES[(method, level)]]
        for task in tasks:
            not_here = None
            if method in NOT_REIMPLEMENTED:
                not_here = "not in hiprl" if papers[task] is not None else "—"
            cells += report.metric_cells(task, "unseen", method, level, papers[task], not_here)
        lines.append(md_row(cells))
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
            lines.append(md_row(cells))
        lines.append("")
    return lines


COMPARISONS = (("hiprl", "planner_only"), ("hiprl", "learning_only"))


def differences(report: Report) -> list[str]:
    lines = [md_row(["task", "rooms", "level", "comparison", "n", "Δ accuracy/success [95% CI]", "real?",
                     "won / lost", "Δ length [95% CI]"]), md_row(["---"] * 4 + ["---:"] * 5)]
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
            lines.append(md_row([TASK_NAMES[task], split, LEVEL_LABELS.get(level or "", "-"),
                                 f"{METHOD_NAMES[better]} − {METHOD_NAMES[other]}", str(diff["n"]),
                                 _signed(diff["score"], True), real, f"{diff['wins']} / {diff['losses']}",
                                 _signed(diff["length"], False)]))
    return lines if found else [("No pair of runs to compare (HIP-RL with Planner Only or Learning Only "
                                "on the same episodes).")]


def question_types(report: Report, task: str = "iqa") -> tuple[list[str], list[tuple[str, dict[str, tuple[int, Estimate]]]]]:
    """The task's by-type table's lines, and the unseen rows' (name, by type) for the figure."""
    kinds = QUESTION_TYPES[task]
    lines = [md_row(["method", "rooms", "n", *kinds]), md_row(["---", "---"] + ["---:"] * (len(kinds) + 1))]
    cells = [cell for cell in report.cells if cell[0] == task]
    for split in {cell[1] for cell in cells}:
        if (task, split, "language_only", None) not in report.cells:
            cells.append((task, split, "language_only", None))  # read from the reference columns
    cells.sort(key=lambda c: (c[1] != "unseen", str(c[1]), _method_order(c[2]), _level_order(c[3])))
    series = []
    for _, split, method, level in cells:
        _, stats = report.lookup(task, split, method, level)
        if stats is None or not stats.by_type:
            continue
        name = METHOD_NAMES.get(method, method) + ("" if level is None else f" ({LEVEL_LABELS[level]})")
        name += " †" if stats.derived_from is not None else ""
        row = [name, str(split), str(stats.n)]
        for kind in kinds:
            count, estimate = stats.by_type.get(kind, (0, Estimate(None)))
            row.append(f"{_percent(estimate)} (n={count})" if count else "no questions")
        lines.append(md_row(row))
        if split == "unseen":
            series.append((name, stats.by_type))
    return (lines if len(lines) > 2 else [f"No {TASK_NAMES[task]} run with episodes.jsonl."]), series


def _method_order(method: str) -> int:
    order = ("oracle", "learning_only", "planner_only", "hiprl", "language_only")
    return order.index(method) if method in order else len(order)


def _level_order(level: str | None) -> int:
    order = (None, "learned", "gt_det", "gt_det_nav", "learned_gt_nav")
    return order.index(level) if level in order else len(order)


def runs_list(report: Report) -> list[str]:
    lines = [md_row(["run", "task", "method", "rooms", "status", "episodes", "look", "reference from"]),
             md_row(["---"] * 8)]
    shown = {id(run) for run in report.cells.values()}
    for run in report.runs:
        status = run.status if id(run) in shown else f"{run.status}, not shown (a later run fills its cell)"
        if run.status == "partial":
            status += f" ({run.done} of {run.episodes})"
        if run.status == "failed":
            status += f": {run.error}"
        reference = (run.metrics or {}).get("reference_from") or "-"
        lines.append(md_row([f"`{run.path}`", TASK_NAMES.get(str(run.task), str(run.task)), run.label, str(run.split),
                             status, str(run.episodes), run.appearance or "not recorded", f"`{reference}`"
                             if reference != "-" else "-"]))
    return lines
