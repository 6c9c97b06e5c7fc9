"""Reference results taken from an earlier evaluation (`eval.reference_from`).

The reference controller's path length (SPL's l_i) and the baseline's success
(SSPL's b) depend only on the episode, so an evaluation may reuse them from an
earlier one of the same episodes instead of running both controllers again.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from hiprl.errors import ConfigError

REFERENCE_KEYS = ("shortest_path_length", "reference_success", "baseline_success")


def reference_rows_path(location: str) -> Path:
    """episodes.jsonl of an earlier evaluation, given it or its output directory."""
    path = Path(location)
    if path.is_dir():
        path = path / "episodes.jsonl"
    if not path.is_file():
        raise ConfigError(f"eval.reference_from={location}: no episodes.jsonl there (give an earlier "
                          f"evaluation's output directory or its episodes.jsonl)")
    return path


def episode_key(scene: str, seed: int, text: str) -> tuple[str, int, str]:
    return scene, int(seed), text


def load_reference_rows(location: str, task: Any, episodes: list[Any]) -> dict[tuple[str, int, str], dict]:
    """The reference and baseline results of `episodes` in an earlier evaluation, by episode.
    A one-line ConfigError when that evaluation lacks any of them."""
    path = reference_rows_path(location)
    rows = {}
    for line in path.read_text().splitlines():
        if line.strip():
            row = json.loads(line)
            if task.text_field in row and all(key in row for key in REFERENCE_KEYS):
                rows[episode_key(row["scene"], row["seed"], row[task.text_field])] = {k: row[k] for k in REFERENCE_KEYS}
    missing = [e for e in episodes if episode_key(e.scene, e.seed, getattr(e, task.text_field)) not in rows]
    if missing:
        raise ConfigError(f"eval.reference_from={location}: {len(missing)} of the {len(episodes)} episodes are not "
                          f"in {path.name} (first: {missing[0].scene} seed {missing[0].seed}); it must be an "
                          f"evaluation of the same {task.name} task, split and seed")
    return rows
