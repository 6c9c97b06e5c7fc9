"""The whole report (`write_report`) and its command line (`main`)."""

from __future__ import annotations

import argparse
import sys
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path

from hiprl.runner.report.curves import find_curves, learning_speed
from hiprl.runner.report.figures import bar_chart, bar_table, question_type_figure
from hiprl.runner.report.runs import SCORE, TASK_NAMES, ReportError, check_comparable, find_runs, table
from hiprl.runner.report.statistics import QUESTION_TYPES, RESAMPLES, column
from hiprl.runner.report.tables import Report, differences, question_types, runs_list, table1, table2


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
        ("The paper's state-of-the-art rows (HIMN on IQUAD, NMC on EQA) are its numbers only: those agents are "
        "not reimplemented here. The paper's planner with global information has 100% and SSPL 1 by definition; "
        "ours is the oracle controller as run, whose path lengths are every run's l_i."), "",
        *table1(report), "",
        "### Table 1, EQA V1 columns: unseen houses", "",
        ("EQA V1 ran in House3D on SUNCG houses; ours are the generated houses (`simulator=house`), each "
        "episode 10 actions from its subject as in the paper. The paper's l_i is those 10 actions; ours is the "
        "oracle's path to the pose it looks at the subject from."), "",
        *table1(report, ("eqa",)), "",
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
              ("Unseen rooms (EQA: unseen houses); a bar per level of ground truth with its 95% interval; black "
              "diamonds are the paper's "
              "Table 1 values (its bar chart's own values for Learning Only and Language Only are not in its "
              "source). Language Only never moves, so one bar; hatched bars are read from reference columns (†)."), ""]
    speed_lines, _ = learning_speed(report, figures_dir)
    lines += ["## Learning speed", "",
              ("Training curves (trailing mean of 10 rows; raw rows faint) against hierarchical steps; the dashed "
              "line is Planner Only's level, the dotted lines the paper's marks (26,000 steps: HIP-RL matches "
              "HIMN's final IQA accuracy; 120,000: converged)."), "", *speed_lines, ""]
    for task in QUESTION_TYPES:
        type_lines, series = question_types(report, task)
        lines += [f"## {TASK_NAMES[task]} accuracy by question type", "", *type_lines, ""]
        if series:
            figure = question_type_figure(series, figures_dir / f"{task}_question_types.png", task)
            lines += [f"![{TASK_NAMES[task]} by question type](figures/{figure.name})", ""]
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
            values = column(run.rows, "shortest_path_length")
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
    parser = argparse.ArgumentParser(prog="python -m hiprl.runner.report",
                                     description="Lay out runs as the paper's tables and figures: OUT/report.md "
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
