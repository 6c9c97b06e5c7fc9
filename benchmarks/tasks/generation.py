"""Time episode generation per split and the Language Only baseline's training,
and record its accuracy per question type.

    python benchmarks/tasks/generation.py   # writes generation.json and generation.md beside itself

Every generation starts from an empty spawn cache, as in a fresh process.
"""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import torch

from hiprl.learning.language_only import (
    DEFAULT_CHECKPOINT,
    LanguageOnlyModel,
    accuracy_by_type,
    train_language_only,
)
from hiprl.tasks import iqa_episodes, splits, vsp_episodes

HERE = Path(__file__).resolve().parent


def timed(make):
    """(result, wall seconds, CPU seconds of this process) from an empty spawn cache."""
    splits.room_contents.cache_clear()
    wall, cpu = time.perf_counter(), time.process_time()
    result = make()
    return result, time.perf_counter() - wall, time.process_time() - cpu


def main() -> None:
    load = os.getloadavg()[0]
    rows = []
    episodes = {}
    for split in ("train", "seen", "unseen"):
        for task, make in (("iqa", lambda: iqa_episodes(split)), ("vsp", lambda: vsp_episodes(split)),
                           ("iqa (first 200)", lambda: iqa_episodes(split, count=200))):
            made, seconds, cpu_seconds = timed(make)
            spawns = splits.room_contents.cache_info().currsize
            rows.append({"split": split, "task": task, "episodes": len(made), "seconds": round(seconds, 2),
                         "cpu_seconds": round(cpu_seconds, 2), "episodes_per_cpu_second": round(len(made) / cpu_seconds),
                         "rooms_spawned": spawns})
            episodes[(split, task)] = made
    model, _, training_seconds = timed(lambda: train_language_only(episodes[("train", "iqa")], seed=0, epochs=3))
    accuracy = {split: accuracy_by_type(model, episodes[(split, "iqa")]) for split in ("train", "seen", "unseen")}
    shipped = LanguageOnlyModel.load(DEFAULT_CHECKPOINT)
    accuracy |= {f"{split} (shipped checkpoint)": accuracy_by_type(shipped, episodes[(split, "iqa")])
                 for split in ("seen", "unseen")}
    result = {"machine": f"{platform.machine()}, {os.cpu_count()} cores, load average {load:.1f} at the start, "
                         f"torch {torch.__version__}",
              "generation": rows, "language_only": {"train_cpu_seconds": round(training_seconds, 2), "epochs": 3,
                                                    "accuracy": accuracy}}
    (HERE / "generation.json").write_text(json.dumps(result, indent=2) + "\n")
    lines = ["# Episode generation and Language Only", "", f"Machine: {result['machine']}. "
             "Command: `python benchmarks/tasks/generation.py`.", "",
             "CPU seconds are this process's own time: wall seconds grow with whatever else the machine runs.", "",
             "| split | task | episodes | wall s | CPU s | episodes per CPU s | rooms spawned |",
             "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['split']} | {r['task']} | {r['episodes']} | {r['seconds']} | {r['cpu_seconds']} | "
              f"{r['episodes_per_cpu_second']} | {r['rooms_spawned']} |" for r in rows]
    lines += ["", f"Language Only: trained on the {len(episodes[('train', 'iqa')])} training questions in "
              f"{training_seconds:.1f} CPU s (3 epochs, seed 0); accuracy of that model:", "",
              "| split | existence | counting | contains | all |", "|---|---|---|---|---|"]
    lines += [f"| {split} | " + " | ".join(f"{100 * scores[k]:.1f}%" for k in ("existence", "counting", "contains", "all"))
              + " |" for split, scores in accuracy.items()]
    (HERE / "generation.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
