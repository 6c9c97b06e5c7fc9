"""The report lays runs out like the paper's Table 1."""

from __future__ import annotations

import json
from pathlib import Path

from hiprl.runner.report import main, method_of, table


def metrics(task: str, controller: str, navigation: str, score: float) -> dict:
    key = "accuracy" if task == "iqa" else "success"
    return {"task": task, "controller": controller, "perception": "gt", "navigation": navigation,
            "split": "unseen", "episodes": 200, key: score, "episode_length": 57.0, "sspl": 0.25}


def test_method_names_say_which_ground_truth_was_used() -> None:
    assert method_of(metrics("iqa", "planner_only", "mapped", 0.7)) == "Planner Only with GT Detections"
    assert method_of(metrics("iqa", "planner_only", "gt", 0.7)) == "Planner Only with GT Detections and Nav"


def test_iqa_and_vsp_of_a_method_share_a_row() -> None:
    rows = table([metrics("iqa", "planner_only", "gt", 0.6807), metrics("vsp", "planner_only", "gt", 0.3172)])
    body = rows.splitlines()[2:]
    assert len(body) == 1
    assert "68.07%" in body[0] and "31.72%" in body[0] and "200/200" in body[0]


def test_command_reads_a_sweep_directory(tmp_path: Path, capsys) -> None:
    for number, task in enumerate(("iqa", "vsp")):
        job = tmp_path / str(number)
        job.mkdir()
        (job / "metrics.json").write_text(json.dumps(metrics(task, "oracle", "gt", 0.9)))
    main([str(tmp_path), "--out", str(tmp_path / "table.md")])
    assert "Planner With Global Information" in capsys.readouterr().out
    assert (tmp_path / "table.md").read_text().count("\n") == 3
