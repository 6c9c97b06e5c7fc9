"""Experiment loggers: where learning curves and results go besides the run directory.

Every run writes its own JSON/JSONL files regardless; a logger mirrors them to
a tracking tool. The interface is four calls: start, log, summary, finish.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any


class NullLogger:
    """Logs nothing beyond the run directory's own files."""

    def start(self, run_dir: Path, name: str, config: dict[str, Any]) -> None:
        pass

    def log(self, values: dict[str, float], step: int) -> None:
        pass

    def summary(self, values: dict[str, Any]) -> None:
        pass

    def finish(self) -> None:
        pass


class WandbLogger:
    """Weights & Biases, one run per Hydra job; offline unless told otherwise."""

    def __init__(self, project: str = "hiprl", mode: str = "offline", group: str | None = None,
                 tags: list[str] | None = None):
        if mode not in ("offline", "online", "disabled"):
            raise ValueError(f"logger.mode={mode!r}: expected offline, online or disabled")
        self.project, self.mode, self.group, self.tags = project, mode, group, list(tags or [])
        self._run = None

    def start(self, run_dir: Path, name: str, config: dict[str, Any]) -> None:
        import wandb  # imported here: wandb is slow to import and most runs do not log to it

        os.environ.setdefault("WANDB_SILENT", "true")
        self._run = wandb.init(
            project=self.project, mode=self.mode, dir=str(run_dir), name=name, group=self.group,
            tags=self.tags, config=config, reinit="finish_previous",
        )

    def log(self, values: dict[str, float], step: int) -> None:
        if self._run is not None:
            self._run.log(values, step=step)

    def summary(self, values: dict[str, Any]) -> None:
        if self._run is not None:
            self._run.summary.update(values)

    def finish(self) -> None:
        if self._run is not None:
            self._run.finish()
            self._run = None
