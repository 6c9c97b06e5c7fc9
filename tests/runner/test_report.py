"""The report lays runs out like the paper's tables and figures, every number with its n and interval."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hiprl.runner.report import (
    Report,
    bootstrap_stats,
    find_runs,
    main,
    method_of,
    paired_difference,
    table,
    write_report,
)
from hiprl.tasks.iqa import iqa_episodes, parse_question
from hiprl.tasks.metrics import EpisodeRecord, summarize

PNG = b"\x89PNG\r\n\x1a\n"


def metrics(task: str, controller: str, navigation: str, score: float, perception: str = "gt",
            split: str = "unseen", episodes: int = 200) -> dict:
    key = "accuracy" if task == "iqa" else "success"
    return {"task": task, "controller": controller, "perception": perception, "navigation": navigation,
            "split": split, "episodes": episodes, key: score, "episode_length": 57.0, "sspl": 0.25}


def test_method_names_say_which_ground_truth_was_used() -> None:
    assert method_of(metrics("iqa", "planner_only", "mapped", 0.7)) == "Planner Only with GT Detections"
    assert method_of(metrics("iqa", "planner_only", "gt", 0.7)) == "Planner Only with GT Detections and Nav"


def test_the_tasks_of_a_method_share_a_row() -> None:
    rows = table([metrics("iqa", "planner_only", "gt", 0.6807), metrics("vsp", "planner_only", "gt", 0.3172)])
    body = rows.splitlines()[2:]
    assert len(body) == 1
    assert "68.07%" in body[0] and "31.72%" in body[0] and "200/-/200" in body[0]  # IQA, no EQA run, VSP


# ---------------------------------------------------------------- synthetic runs with episodes

QUESTIONS = [episode for episode in iqa_episodes("unseen", count=30)]


def episode_rows(task: str, successes: list[bool], lengths: list[int] | None = None) -> list[dict]:
    """episodes.jsonl rows of the first len(successes) unseen episodes (IQA: real IQUAD questions)."""
    rows = []
    for index, success in enumerate(successes):
        row = {"scene": f"FloorPlan{index % 5 + 1}", "seed": 2_000_000 + index, "success": success,
               "length": (lengths or [40] * len(successes))[index], "shortest_path_length": 30 + index % 7,
               "reference_success": index % 10 != 0, "baseline_success": index % 2 == 0}
        if task == "iqa":
            row.update(scene=QUESTIONS[index].scene, seed=QUESTIONS[index].seed, question=QUESTIONS[index].question)
        else:
            row.update(task="Put a mug in the sink.", baseline_success=False)
        rows.append(row)
    return rows


def write_run(directory: Path, task: str, controller: str, perception: str, navigation: str,
              successes: list[bool], split: str = "unseen", lengths: list[int] | None = None) -> Path:
    directory.mkdir(parents=True)
    rows = episode_rows(task, successes, lengths)
    records = [EpisodeRecord(r["scene"], r["seed"], r.get("question", r.get("task")), None, None, r["success"],
                             r["length"], r["shortest_path_length"]) for r in rows]
    b = sum(r["baseline_success"] for r in rows) / len(rows)
    summary = summarize(records, task, baseline_accuracy=b)
    (directory / "metrics.json").write_text(json.dumps({
        **summary, "controller": controller, "perception": perception, "navigation": navigation, "split": split}))
    (directory / "episodes.jsonl").write_text("".join(json.dumps(row) + "\n" for row in rows))
    return directory


def test_bootstrap_reproduces_the_metrics_and_brackets_them() -> None:
    rows = episode_rows("iqa", [i % 3 != 0 for i in range(30)], [20 + 3 * i for i in range(30)])
    records = [EpisodeRecord(r["scene"], r["seed"], r["question"], None, None, r["success"], r["length"],
                             r["shortest_path_length"]) for r in rows]
    b = sum(r["baseline_success"] for r in rows) / len(rows)
    expected = summarize(records, "iqa", baseline_accuracy=b)
    column = lambda key: np.array([float(r[key]) for r in rows])
    stats = bootstrap_stats(column("success"), column("length"), column("shortest_path_length"),
                            column("baseline_success"), "iqa", resamples=500, seed=3)
    assert stats.n == 30
    for estimate, key in ((stats.score, "accuracy"), (stats.length, "episode_length"), (stats.spl, "spl"),
                          (stats.sspl, "sspl")):
        assert estimate.value == pytest.approx(expected[key])
        assert estimate.low <= estimate.value <= estimate.high and estimate.low < estimate.high
    again = bootstrap_stats(column("success"), column("length"), column("shortest_path_length"),
                            column("baseline_success"), "iqa", resamples=500, seed=3)
    assert again == stats  # seeded: the same report twice


def test_paired_difference_counts_episodes_won_and_lost(tmp_path: Path) -> None:
    a = write_run(tmp_path / "a", "vsp", "hiprl", "gt", "mapped", [True, True, False, True])
    b = write_run(tmp_path / "b", "vsp", "planner_only", "gt", "mapped", [False, True, True, False])
    first, second = find_runs([a, b])
    diff = paired_difference(first, second, resamples=200)
    assert diff["n"] == 4 and (diff["wins"], diff["losses"]) == (2, 1)
    assert diff["score"].value == pytest.approx(0.25)


def sweep(tmp_path: Path) -> Path:
    root = tmp_path / "sweep"
    successes = [i % 4 != 0 for i in range(12)]
    write_run(root / "iqa" / "unseen_planner_only_gt_det", "iqa", "planner_only", "gt", "mapped", successes)
    write_run(root / "iqa" / "unseen_hiprl_gt_det", "iqa", "hiprl", "gt", "mapped", [True] * 12, lengths=[90] * 12)
    write_run(root / "vsp" / "unseen_reference", "vsp", "oracle", "gt", "gt", [True] * 11 + [False])
    write_run(root / "iqa" / "seen_hiprl_gt_det", "iqa", "hiprl", "gt", "mapped", [True] * 12, split="seen")
    failed = root / "vsp" / "unseen_learning_only"
    failed.mkdir(parents=True)
    (failed / "failed.json").write_text(json.dumps({
        "job": "vsp/unseen_learning_only", "error": "no checkpoint at learning_only_vsp.pt", "task": "vsp",
        "controller": "learning_only", "perception": "learned", "navigation": "mapped", "split": "unseen",
        "episodes": 12}))
    return root


def table_row(text: str, name: str) -> list[str]:
    line = next(line for line in text.splitlines() if line.startswith(f"| {name} |"))
    return [cell.strip() for cell in line.strip("|").split("|")]


def test_report_lays_out_table1_with_intervals_paper_numbers_and_marked_gaps(tmp_path: Path, capsys) -> None:
    root = sweep(tmp_path)
    main([str(root), "--out", str(tmp_path / "out"), "--resamples", "200"])
    assert "report: " in capsys.readouterr().out
    text = (tmp_path / "out" / "report.md").read_text()
    row = table_row(text, "Planner Only with GT Detections")
    # IQA: n, accuracy [CI], paper, length [CI], paper, SSPL [CI], paper; then VSP the same
    assert row[1] == "12" and row[2].startswith("75.0% [") and row[3] == "74.53%"
    assert row[4].startswith("40.0 [") and row[5] == "169.8"
    assert row[8] == "no run" and row[9] == "—" and row[10] == "43.44%"  # no VSP run: marked, not invented
    hiprl_nav = table_row(text, "HIP-RL with GT Detections and Nav")
    assert hiprl_nav[1] == "no run" and hiprl_nav[3] == "83.30%"
    oracle = table_row(text, "Planner With Global Information (shortest-path estimate)")
    assert oracle[8] == "12" and oracle[9].startswith("91.7% [")  # VSP: its own run
    assert oracle[1].startswith("12†")  # IQA: read from a run's reference columns, and marked
    assert "HIP-RL − Planner Only" in text  # the paired comparison
    assert "failed" in table_row(text, "Learning Only (learned detections)")[7]  # IQA, EQA, then VSP
    assert "no checkpoint at learning_only_vsp.pt" in text
    for figure in ("bar_chart.png", "iqa_question_types.png"):
        assert (tmp_path / "out" / "figures" / figure).read_bytes()[:8] == PNG


def test_table2_sets_seen_beside_unseen(tmp_path: Path) -> None:
    text = write_report([sweep(tmp_path)], tmp_path / "out", resamples=100).read_text()
    table2 = text[text.index("## Table 2"):text.index("## Which differences")]
    row = table_row(table2, "HIP-RL + GT Det")
    assert row[1] == "12" and row[2].startswith("100.0%") and row[3] == "81.25%"  # unseen
    assert row[8] == "12" and row[10] == "87.04%"  # seen, beside it
    assert table_row(table2, "HIP-RL")[1] == "no run"


def test_iqa_accuracy_by_question_type(tmp_path: Path) -> None:
    text = write_report([sweep(tmp_path)], tmp_path / "out", resamples=100).read_text()
    section = text[text.index("## IQA accuracy by question type"):]
    row = table_row(section, "Planner Only (GT Detections)")
    kinds = [parse_question(q.question).type for q in QUESTIONS[:12]]
    solved = [i % 4 != 0 for i in range(12)]
    existence = [s for s, k in zip(solved, kinds, strict=True) if k == "existence"]
    assert row[3].startswith(f"{100 * sum(existence) / len(existence):.1f}%")
    assert row[3].endswith(f"(n={len(existence)})")


def test_a_later_run_of_the_same_cell_is_shown_and_the_earlier_listed(tmp_path: Path) -> None:
    first = write_run(tmp_path / "a" / "po", "vsp", "planner_only", "gt", "gt", [True] * 4)
    second = write_run(tmp_path / "b" / "po", "vsp", "planner_only", "gt", "gt", [False] * 4)
    text = write_report([first.parent, second.parent], tmp_path / "out", resamples=50).read_text()
    assert table_row(text, "Planner Only with GT Detections and Nav")[9].startswith("0.0%")
    assert f"| `{first}` |" in text and "not shown (a later run fills its cell)" in text


def test_a_partial_run_says_how_far_it_got(tmp_path: Path) -> None:
    run = tmp_path / "runs" / "hiprl"
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "hydra.yaml").write_text(
        "hydra:\n  runtime:\n    choices:\n      task: iqa\n      controller: hiprl\n      perception: learned\n"
        "      navigation: mapped\n")
    (run / ".hydra" / "config.yaml").write_text("split: unseen\neval:\n  episodes: 200\n")
    (run / "episodes.partial.jsonl").write_text('{"config_sha256": "x"}\n{"index": 0}\n{"index": 1}\n')
    text = write_report([tmp_path / "runs"], tmp_path / "out", resamples=10).read_text()
    assert table_row(text, "HIP-RL")[1].startswith("partial: 2 of 200")


def test_a_stopped_evaluation_is_reported_as_partial_without_its_hydra_folder(tmp_path: Path, monkeypatch) -> None:
    """results/ keeps episodes.partial.jsonl but not .hydra/: the partial file's first line says
    what run it is, so a fresh clone's report still places it."""
    from types import SimpleNamespace

    from omegaconf import OmegaConf

    from hiprl.runner import evaluate as evaluation

    def one_then_stop(cfg, episodes, reference_rows, agent):
        yield 0, {"scene": episodes[0].scene, "seed": episodes[0].seed}
        raise KeyboardInterrupt

    monkeypatch.setattr(evaluation, "iter_results", one_then_stop)
    run = tmp_path / "runs" / "hiprl"
    run.mkdir(parents=True)
    episodes = [SimpleNamespace(scene="FloorPlan1", seed=seed) for seed in range(3)]
    identity = {"task": "iqa", "controller": "hiprl", "perception": "learned", "navigation": "mapped",
                "split": "unseen", "episodes": 3}
    cfg = OmegaConf.create({"eval": {"workers": 1, "progress": False}, "seed": 0})
    with pytest.raises(KeyboardInterrupt):
        evaluation.run_episodes(cfg, episodes, run / "episodes.partial.jsonl", identity=identity)
    text = write_report([tmp_path / "runs"], tmp_path / "out", resamples=10).read_text()
    assert table_row(text, "HIP-RL")[1].startswith("partial: 1 of 3")


def test_a_complete_run_says_its_look_without_its_hydra_folder(tmp_path: Path) -> None:
    """results/ keeps metrics.json but not .hydra/: the look the run was evaluated in comes from
    metrics.json, so a fresh clone's report lists it as the machine that ran it did."""
    run = tmp_path / "runs" / "planner_only"
    run.mkdir(parents=True)
    (run / "metrics.json").write_text(json.dumps({**metrics("iqa", "planner_only", "mapped", 0.7),
                                                  "appearance": "varied"}))
    text = write_report([tmp_path / "runs"], tmp_path / "out", resamples=10).read_text()
    listed = next(line for line in text.splitlines() if line.startswith("| `") and "planner_only" in line)
    assert "| varied |" in listed


def test_learning_speed_figure_from_training_curves(tmp_path: Path) -> None:
    root = sweep(tmp_path)
    curves = tmp_path / "curves"
    curves.mkdir()
    lines = ["hierarchical_steps,environment_steps,episodes,success,return"]
    lines += [f"{100 * (i + 1)},{1000 * (i + 1)},{20 * (i + 1)},{i / 40},{i / 20 - 1}" for i in range(40)]
    (curves / "iqa_scratch.csv").write_text("\n".join(lines) + "\n")
    text = write_report([root, curves], tmp_path / "out", resamples=50).read_text()
    section = text[text.index("## Learning speed"):text.index("## IQA accuracy")]
    assert "figures/learning_speed_iqa.png" in section and "HIP-RL: iqa_scratch" in section
    assert "no Learning Only curve found" in section
    assert "VSP: no training curve found" in section
    assert (tmp_path / "out" / "figures" / "learning_speed_iqa.png").read_bytes()[:8] == PNG


def test_metrics_only_runs_still_report_without_intervals(tmp_path: Path) -> None:
    for number, task in enumerate(("iqa", "vsp")):
        job = tmp_path / str(number)
        job.mkdir()
        (job / "metrics.json").write_text(json.dumps(metrics(task, "planner_only", "gt", 0.9)))
    report = Report(find_runs([tmp_path]), resamples=10)
    text = write_report([tmp_path], tmp_path / "out", resamples=10).read_text()
    assert table_row(text, "Planner Only with GT Detections and Nav")[2] == "90.0%"  # no interval: no episodes
    assert "has no episodes.jsonl" in text and len(report.cells) == 2


@pytest.mark.parametrize("case", ["empty", "mixed"])
def test_nothing_to_report_or_runs_that_cannot_be_compared_say_so_in_one_line(tmp_path: Path, case: str,
                                                                              capsys) -> None:
    if case == "mixed":  # 12 episodes beside 4 of the same task and split
        sweep(tmp_path)
        write_run(tmp_path / "sweep" / "quick" / "po", "iqa", "planner_only", "gt", "gt", [True] * 4)
    else:
        (tmp_path / "sweep").mkdir()
    with pytest.raises(SystemExit) as raised:
        main([str(tmp_path / "sweep"), "--out", str(tmp_path / "out")])
    assert raised.value.code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hiprl: error:")
    assert ("cover different episodes" if case == "mixed" else "no runs under") in lines[0]
    assert not (tmp_path / "out" / "report.md").exists()


def write_eqa_run(directory: Path, controller: str, navigation: str, successes: list[bool]) -> Path:
    """An EQA run: questions of each EQA type, Language Only right on every third."""
    from hiprl.tasks.eqa import EQAQuestion

    kinds = [EQAQuestion("color", "sofa"), EQAQuestion("location", "piano"),
             EQAQuestion("color_room", "bed", "bedroom"), EQAQuestion("relate", "sofa", "living room", "next to")]
    directory.mkdir(parents=True)
    rows = [{"scene": f"house-unseen-{index}", "seed": index, "question": kinds[index % 4].text,
             "success": success, "length": 20, "shortest_path_length": 10, "reference_success": True,
             "baseline_success": index % 3 == 0} for index, success in enumerate(successes)]
    (directory / "metrics.json").write_text(json.dumps({
        "task": "eqa", "controller": controller, "perception": "gt", "navigation": navigation, "split": "unseen",
        "episodes": len(rows), "accuracy": sum(successes) / len(rows)}))
    (directory / "episodes.jsonl").write_text("".join(json.dumps(row) + "\n" for row in rows))
    return directory


def test_eqa_has_table1_columns_of_its_own_a_bar_and_its_question_types(tmp_path: Path) -> None:
    root = sweep(tmp_path)
    write_eqa_run(root / "eqa" / "unseen_planner_only_gt_det", "planner_only", "mapped", [True, False] * 6)
    text = write_report([root], tmp_path / "out", resamples=100).read_text()
    block = text[text.index("### Table 1, EQA V1 columns"):text.index("## Table 2")]
    row = table_row(block, "Planner Only with GT Detections")
    assert row[1] == "12" and row[2].startswith("50.0% [") and row[3] == "54.15%" and row[5] == "22.8"
    # SSPL is shifted by Language Only's accuracy (4 of 12), as IQA's: (0.5 - 1/3) / (2/3) * SPL 0.25
    assert row[6].startswith("0.062 [")
    assert table_row(block, "NMC (the paper's EQA state of the art)")[3] == "53.58%"
    assert table_row(block, "HIP-RL")[1] == "no run" and table_row(block, "HIP-RL")[3] == "58.41%"
    assert "HIMN" not in block  # the paper gives HIMN no EQA number
    section = text[text.index("## EQA accuracy by question type"):]
    by_type = table_row(section, "Planner Only (GT Detections)")
    # location, color, color_room, relate; every color and color_room question answered right
    assert [cell.split("%")[0] for cell in by_type[3:]] == ["0.0", "100.0", "100.0", "0.0"]
    assert all(cell.endswith("(n=3)") for cell in by_type[3:])
    assert "| EQA n | EQA accuracy |" in text.replace("| paper |", "|")
    assert (tmp_path / "out" / "figures" / "eqa_question_types.png").read_bytes()[:8] == PNG
