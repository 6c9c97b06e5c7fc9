"""Same seed, same config, same numbers: on an idle machine and beside CPU hogs, with one worker
and with several. The episodes are large IQA tours (counting and existence questions over a
whole kitchen), where a wall-clock planner budget used to change lengths and l_i with load."""

from __future__ import annotations

import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

from test_evaluate import run_evaluation

TOURS = ["task=iqa", "controller=planner_only", "seed=5", "eval.episodes=6", "eval.progress=false",
         "simulator.width=32", "simulator.height=32"]
TIMING = {"seconds", "episodes_per_second", "wall_seconds"}


def evaluate(run_dir: Path, *overrides: str) -> tuple[dict, list[dict]]:
    metrics, episodes = run_evaluation(run_dir, *TOURS, *overrides, timeout=600)
    return _without_timing(metrics), [_without_timing(e) for e in episodes]


def _without_timing(record: dict) -> dict:
    return {k: v for k, v in record.items() if k not in TIMING and not k.endswith("_seconds")}


@contextmanager
def cpu_hogs(count: int = 2):
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(count)]
    try:
        yield
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()


def test_idle_and_loaded_runs_give_identical_results(tmp_path: Path) -> None:
    idle = evaluate(tmp_path / "idle")
    with cpu_hogs():
        loaded = evaluate(tmp_path / "loaded", "eval.workers=2")
    assert any("How many" in e["question"] for e in idle[1])  # the tours where drift showed
    assert idle[1] == loaded[1]
    assert idle[0] == loaded[0]
