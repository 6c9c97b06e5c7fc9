"""`python -m hiprl.runner.report RUN_DIR... [--out FILE]`: results laid out like the paper's Table 1.

Reads the `metrics.json` of each run directory (a single run, or every job of a
multirun sweep below the given directory) and prints one markdown row per run:
the method, then accuracy or success, episode length and SSPL for IQA and VSP.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

METHOD_NAMES = {
    "planner_only": "Planner Only",
    "oracle": "Planner With Global Information",
    "hiprl": "HIP-RL",
    "learning_only": "Learning Only",
    "language_only": "Language Only",
    "random": "Random",
    "scripted": "Scripted hierarchy",
}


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


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Lay out runs' metrics.json like the paper's Table 1.")
    parser.add_argument("paths", nargs="+", type=Path, help="run directories, sweep directories or metrics.json files")
    parser.add_argument("--out", type=Path, help="also write the table to this file")
    args = parser.parse_args(argv)
    runs = find_metrics(args.paths)
    if not runs:
        parser.error(f"no metrics.json under {', '.join(map(str, args.paths))}")
    text = table(runs)
    print(text)
    if args.out:
        args.out.write_text(text + "\n")


if __name__ == "__main__":
    main()
