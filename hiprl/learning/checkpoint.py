"""Checkpoints of the Meta-Controller (and Learning Only): saved atomically, checked on load.

A checkpoint is one torch file holding everything a run needs to continue
or to be evaluated: the network's config and weights, the vocabulary it reads
text with, the optimiser's state, the step counters and the RNG states.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path
from typing import Any

import torch

from hiprl.errors import ConfigError

FORMAT = "hiprl-meta-controller/1"
CHECKPOINT_NAME = "checkpoint.pt"


class CheckpointError(ConfigError):
    """A checkpoint is missing, unreadable or does not fit the configuration."""


def train_command(task: str, kind: str) -> str:
    return f"python -m hiprl mode=train task={task} controller={kind}"


def save_checkpoint(path: str | Path, contents: dict[str, Any], checkpoint_format: str = FORMAT) -> None:
    """Write `contents`, marked as of `checkpoint_format`, to a temporary file beside `path`, then rename:
    a kill mid-write leaves the previous checkpoint intact."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(temporary, "wb") as stream:
        torch.save({"format": checkpoint_format, **contents}, stream)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(temporary, path)


def resolve_checkpoint_path(path: str | Path) -> Path:
    """A checkpoint file, or a training output directory holding one."""
    path = Path(path)
    return path / CHECKPOINT_NAME if path.is_dir() else path


def read_checkpoint(path: Path, expected_format: str, how: str, what: str = "checkpoint",
                    weights_only: bool = False) -> dict[str, Any]:
    """A torch checkpoint's contents, checked to be of `expected_format`. CheckpointError
    (one line ending in `how`, the command that makes one) when it is missing, unreadable
    or of another format."""
    if not path.is_file():
        raise CheckpointError(f"no {what} at {path}: {how}")
    try:
        contents = torch.load(path, map_location="cpu", weights_only=weights_only)
    except (OSError, RuntimeError, EOFError, pickle.UnpicklingError) as error:
        raise CheckpointError(f"cannot read {what} {path} ({type(error).__name__}): {how}") from None
    if not isinstance(contents, dict) or contents.get("format") != expected_format:
        found = contents.get("format") if isinstance(contents, dict) else type(contents).__name__
        raise CheckpointError(f"{path} is not a {expected_format} checkpoint (found {found!r}): {how}")
    return contents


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
