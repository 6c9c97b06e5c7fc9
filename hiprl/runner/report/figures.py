"""Figures: the bar chart of accuracy and success per method and task (and its table), accuracy by
question type."""

from __future__ import annotations

from pathlib import Path

from hiprl.runner.paper import paper_value
from hiprl.runner.report.runs import (
    LEVEL_FREE,
    LEVEL_LABELS,
    METHOD_NAMES,
    PAPER_TASK_ORDER,
    SCORE,
    TASK_NAMES,
    places,
)
from hiprl.runner.report.statistics import QUESTION_TYPES, Estimate
from hiprl.runner.report.tables import Report, md_row


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot

    return pyplot


BAR_LEVELS = ("learned", "gt_det", "gt_det_nav")


def bar_chart(report: Report, out: Path) -> Path:
    """Accuracy (IQA, EQA) and success (VSP) per method, a bar per level of ground truth, 95%
    intervals, the paper's values as black diamonds; a missing bar says why."""
    from hiprl.runner.paper import BAR_METHODS

    plt = _pyplot()
    figure, axes = plt.subplots(1, len(PAPER_TASK_ORDER), figsize=(6 * len(PAPER_TASK_ORDER), 5.2),
                                layout="constrained", sharey=True)
    width = 0.26
    for axis, task in zip(axes, PAPER_TASK_ORDER, strict=True):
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
        axis.set(title=f"{TASK_NAMES[task]} (unseen {places(task)}): {SCORE[task]}", ylim=(0, 1.08),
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
    """The bar chart's numbers: a row per bar, the tasks side by side."""
    from hiprl.runner.paper import BAR_METHODS

    header = ["method"]
    for task in PAPER_TASK_ORDER:
        header += [f"{TASK_NAMES[task]} n", f"{TASK_NAMES[task]} {SCORE[task]}", "paper"]
    lines = [md_row(header), md_row(["---"] + ["---:"] * (len(header) - 1))]
    for method in BAR_METHODS:
        levels = [level for task in PAPER_TASK_ORDER for level in bar_levels(report, task, method)]
        for level in dict.fromkeys(levels):
            name = METHOD_NAMES[method] + ("" if level is None else f" ({LEVEL_LABELS[level]})")
            cells = [name]
            for task in PAPER_TASK_ORDER:
                paper = paper_value(method, level, task)
                cells += report.metric_cells(task, "unseen", method, level, paper)[:3]
            lines.append(md_row(cells))
    return lines


def question_type_figure(series: list[tuple[str, dict[str, tuple[int, Estimate]]]], out: Path,
                         task: str = "iqa") -> Path:
    kinds = QUESTION_TYPES[task]
    plt = _pyplot()
    figure, axis = plt.subplots(figsize=(max(7, 1.6 * len(series) + 4), 4.5), constrained_layout=True)
    width = 0.8 / max(len(series), 1)
    for index, (name, by_type) in enumerate(series):
        label = name  # on the series' first bar only
        for position, kind in enumerate(kinds):
            _count, estimate = by_type.get(kind, (0, Estimate(None)))
            if estimate.value is None:
                continue
            x = position + (index - (len(series) - 1) / 2) * width
            errors = None if estimate.low is None else [[estimate.value - estimate.low], [estimate.high - estimate.value]]
            axis.bar(x, estimate.value, width * 0.92, color=f"C{index}", yerr=errors, capsize=2, label=label)
            label = None
    axis.set_xticks(range(len(kinds)), kinds)
    axis.set(ylim=(0, 1.05), ylabel="accuracy",
             title=f"{TASK_NAMES[task]} accuracy by question type (unseen {places(task)}, 95% CI)")
    axis.grid(axis="y", alpha=0.3)
    axis.legend(fontsize=7, loc="lower right")
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=120)
    plt.close(figure)
    return out
