"""Checkpoint files: torch files marked with their format, saved atomically, checked on load.

Every trainer (A3C's Meta-Controller, Learning Only, Language Only, the
perception networks) writes its state through these two calls, each with its
own format name, so a file of one kind handed to another fails in one line.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path
from typing import Any

import torch

from hiprl.errors import ConfigError


class CheckpointError(ConfigError):
    """A checkpoint is missing, unreadable or does not fit the configuration."""


def save_checkpoint(path: str | Path, contents: dict[str, Any], checkpoint_format: str) -> None:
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
