"""Runs: finding and loading them (`Run`), whether they compare, one per cell; the names
the report's modules share; the flat table of runs' metrics.json."""

from __future__ import annotations

import contextlib
import json
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hiprl.errors import HiprlError
from hiprl.runner.paper import LEVEL_NAMES
from hiprl.tasks.metrics import SUCCESS_KEY

METHOD_NAMES = {
    "planner_only": "Planner Only",
    "oracle": "Planner With Global Information",
    "hiprl": "HIP-RL",
    "learning_only": "Learning Only",
    "language_only": "Language Only",
    "random": "Random",
    "scripted": "Scripted hierarchy",
    "himn": "HIMN",
    "nmc": "NMC",
}
SCORE = dict(SUCCESS_KEY)  # task -> the metrics.json key of its score
TASK_NAMES = {"iqa": "IQA", "eqa": "EQA", "vsp": "VSP"}
PAPER_TASK_ORDER = ("iqa", "eqa", "vsp")  # the paper's Table 1 columns


def places(task: str) -> str:
    """What a task's episodes happen in: EQA's houses, the others' rooms."""
    return "houses" if task == "eqa" else "rooms"
LEVEL_FREE = ("oracle", "language_only")  # their results do not depend on perception or navigation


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
    """Markdown: one row per method (and split), the tasks side by side in the paper's order."""
    rows: dict[tuple[str, str], dict[str, dict]] = defaultdict(dict)
    for metrics in runs:
        rows[(method_of(metrics), metrics["split"])][metrics["task"]] = metrics
    header = ["method", "split"]
    for task in PAPER_TASK_ORDER:
        header += [f"{TASK_NAMES[task]} {SCORE[task]}", f"{TASK_NAMES[task]} length", f"{TASK_NAMES[task]} SSPL"]
    lines = ["| " + " | ".join(header) + f" | episodes ({'/'.join(TASK_NAMES[t] for t in PAPER_TASK_ORDER)}) |",
             "|" + "---|" * (len(header) + 1)]
    for (method, split), by_task in sorted(rows.items()):
        cells = [method, split]
        for task in PAPER_TASK_ORDER:
            metrics = by_task.get(task, {})
            cells += [_cell(metrics.get(SCORE[task]), True), _cell(metrics.get("episode_length")),
                      _cell(metrics.get("sspl"))]
        counts = "/".join(str(by_task.get(task, {}).get("episodes", "-")) for task in PAPER_TASK_ORDER)
        lines.append("| " + " | ".join(cells) + f" | {counts} |")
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


def hydra_config(run_dir: Path) -> dict[str, Any]:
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


def _partial_identity(partial: Path) -> dict[str, Any]:
    """What an interrupted evaluation's first line says it is (hiprl.runner.evaluate.run_episodes);
    {} for a file written before it said so."""
    with contextlib.suppress(OSError, ValueError), partial.open() as stream:
        header = json.loads(stream.readline())
        if isinstance(header, dict) and isinstance(header.get("run"), dict):
            return header["run"]
    return {}


def load_run(run_dir: Path) -> Run | None:
    """The run in `run_dir`, or None when it holds none."""
    config = hydra_config(run_dir)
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
                   rows=rows, appearance=metrics.get("appearance") or config.get("appearance"))
    if partial.is_file() and not config.get("task"):  # a committed partial run: no .hydra/ beside it
        config = _partial_identity(partial)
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


def episode_key(row: dict) -> tuple:
    return row.get("scene"), row.get("seed"), row.get("question", row.get("task"))


def check_comparable(runs: Iterable[Run]) -> None:
    """A ReportError naming two runs of one task and split over different episodes."""
    by_set: dict[tuple, dict[Any, Run]] = defaultdict(dict)
    for run in runs:
        if run.status != "complete":
            continue
        signature = frozenset(map(episode_key, run.rows)) if run.rows is not None else None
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
