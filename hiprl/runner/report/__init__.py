"""`python -m hiprl.runner.report DIR... [--out OUTDIR]`: runs laid out as the paper's results.

Reads every run below the given directories (a run is a directory with
`metrics.json` and `episodes.jsonl`; a sweep job that failed leaves
`failed.json`, an interrupted evaluation `episodes.partial.jsonl`) and every
training run's learning curve (`learning_curve.csv`, or a CSV with its
columns), and writes OUTDIR/report.md and OUTDIR/figures/*.png (OUTDIR: the
first DIR unless given):

- Table 1 (unseen rooms; learned detections, GT Detections, GT Detections and
  Nav x Planner Only and HIP-RL, and the planner with global information), IQA
  and VSP, then its EQA columns, and Table 2 (HIP-RL on seen and unseen rooms,
  IQA and VSP: EQA has unseen houses only), the paper's number beside each of ours;
- which differences are real: paired bootstrap intervals of HIP-RL minus
  Planner Only (and Learning Only) on the same episodes;
- the bar chart of accuracy or success per method and task (IQA, EQA, VSP);
- the learning-speed figure: training curves of HIP-RL and Learning Only
  against hierarchical steps, Planner Only's level, the paper's 26k and 120k;
- accuracy by question type: IQA's (existence, counting, contains) and EQA's
  (location, color, color_room, relate).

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

from hiprl.runner.report.curves import CURVE_COLUMNS, find_curves, learning_speed, planner_level
from hiprl.runner.report.figures import BAR_LEVELS, bar_chart, bar_levels, bar_table, question_type_figure
from hiprl.runner.report.runs import (
    LEVEL_FREE,
    LEVEL_LABELS,
    METHOD_NAMES,
    PAPER_TASK_ORDER,
    SCORE,
    TASK_NAMES,
    ReportError,
    Run,
    assign_cells,
    check_comparable,
    find_metrics,
    find_runs,
    level_of,
    load_run,
    method_of,
    table,
)
from hiprl.runner.report.statistics import (
    QUESTION_TYPES,
    RESAMPLES,
    Estimate,
    Stats,
    bootstrap_stats,
    by_question_type,
    derived_stats,
    paired_difference,
    question_type,
    run_stats,
)
from hiprl.runner.report.tables import (
    COMPARISONS,
    NOT_REIMPLEMENTED,
    REFERENCE_COLUMNS,
    ROW_NAMES,
    TABLE1_ROWS,
    TASK_COLUMNS,
    Report,
    differences,
    question_types,
    runs_list,
    table1,
    table2,
)
from hiprl.runner.report.write import main, write_report

__all__ = [
    "BAR_LEVELS",
    "COMPARISONS",
    "CURVE_COLUMNS",
    "LEVEL_FREE",
    "LEVEL_LABELS",
    "METHOD_NAMES",
    "NOT_REIMPLEMENTED",
    "PAPER_TASK_ORDER",
    "QUESTION_TYPES",
    "REFERENCE_COLUMNS",
    "RESAMPLES",
    "ROW_NAMES",
    "SCORE",
    "TABLE1_ROWS",
    "TASK_COLUMNS",
    "TASK_NAMES",
    "Estimate",
    "Report",
    "ReportError",
    "Run",
    "Stats",
    "assign_cells",
    "bar_chart",
    "bar_levels",
    "bar_table",
    "bootstrap_stats",
    "by_question_type",
    "check_comparable",
    "derived_stats",
    "differences",
    "find_curves",
    "find_metrics",
    "find_runs",
    "learning_speed",
    "level_of",
    "load_run",
    "main",
    "method_of",
    "paired_difference",
    "planner_level",
    "question_type",
    "question_type_figure",
    "question_types",
    "run_stats",
    "runs_list",
    "table",
    "table1",
    "table2",
    "write_report",
]
