"""Learning curves: one row per logging window of a training loop.

Rows go to `learning_curve.jsonl` and `learning_curve.csv` in the run
directory, and to an experiment logger (the runner's NullLogger or
WandbLogger: anything with `log(values, step)`) when one is given.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any, Protocol


class ExperimentLogger(Protocol):
    def log(self, values: dict[str, float], step: int) -> None: ...


class CurveWriter:
    """Rows of `fields`, counted by `step_key` (A3C counts hierarchical steps, perception training its steps)."""

    def __init__(self, run_dir: str | Path, fields: tuple[str, ...], step_key: str,
                 logger: ExperimentLogger | None = None) -> None:
        run_dir = Path(run_dir)
        run_dir.mkdir(parents=True, exist_ok=True)
        self.jsonl_path = run_dir / "learning_curve.jsonl"
        self.csv_path = run_dir / "learning_curve.csv"
        self.logger = logger
        self.fields, self.step_key = fields, step_key

    def rows(self) -> list[dict[str, Any]]:
        if not self.jsonl_path.is_file():
            return []
        return [json.loads(line) for line in self.jsonl_path.read_text().splitlines() if line.strip()]

    def keep_until(self, step: int) -> None:
        """On resume: drop rows written after the checkpoint, so no window is counted twice."""
        kept = [row for row in self.rows() if row[self.step_key] <= step]
        self._rewrite(kept)

    def write(self, row: dict[str, Any]) -> None:
        row = {name: row.get(name) for name in self.fields}
        with open(self.jsonl_path, "a") as stream:
            stream.write(json.dumps(row) + "\n")
        new_csv = not self.csv_path.is_file()
        with open(self.csv_path, "a", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=self.fields)
            if new_csv:
                writer.writeheader()
            writer.writerow(row)
        if self.logger is not None:
            self.logger.log({k: v for k, v in row.items() if v is not None}, step=row[self.step_key])

    def _rewrite(self, rows: Iterable[dict[str, Any]]) -> None:
        rows = list(rows)
        self.jsonl_path.write_text("".join(json.dumps(row) + "\n" for row in rows))
        with open(self.csv_path, "w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=self.fields)
            writer.writeheader()
            writer.writerows(rows)
