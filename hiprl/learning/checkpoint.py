"""Checkpoints of the Meta-Controller (and Learning Only): the format A3C saves and loads.

A checkpoint is one torch file holding everything a run needs to continue
or to be evaluated: the network's config and weights, the vocabulary it reads
text with, the optimiser's state, the step counters and the RNG states.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hiprl.artifacts import CheckpointError, read_checkpoint

FORMAT = "hiprl-meta-controller/1"
CHECKPOINT_NAME = "checkpoint.pt"


def train_command(task: str, kind: str) -> str:
    return f"python -m hiprl mode=train task={task} controller={kind}"


def resolve_checkpoint_path(path: str | Path) -> Path:
    """A checkpoint file, or a training output directory holding one."""
    path = Path(path)
    return path / CHECKPOINT_NAME if path.is_dir() else path


def load_checkpoint(path: str | Path, task: str | None = None, kind: str | None = None) -> dict[str, Any]:
    """The checkpoint's contents; CheckpointError (one line, with the command that trains
    one) when it is missing, unreadable, or for another task or controller."""
    path = resolve_checkpoint_path(path)
    how = f"train one with `{train_command(task or 'TASK', kind or 'hiprl')}`"
    contents = read_checkpoint(path, FORMAT, how)
    for key, expected in (("task", task), ("kind", kind)):
        if expected is not None and contents[key] != expected:
            raise CheckpointError(
                f"{path} was trained for {key}={contents[key]}, not {expected}: {how}"
            )
    return contents
