"""An evaluation run writes the results files BRIEF's public interface promises."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from hiprl.runner.evaluate import run_fingerprint

FAST = ["controller=random", "controller@eval.reference=random", "controller@eval.baseline=random",
        "simulator.width=32", "simulator.height=32", "eval.progress=false"]


def run_evaluation(run_dir: Path, *overrides: str, timeout: float = 300) -> tuple[dict, list[dict]]:
    """`python -m hiprl OVERRIDES` into run_dir: its metrics.json and episodes.jsonl."""
    result = subprocess.run(
        [sys.executable, "-m", "hiprl", *overrides, f"hydra.run.dir={run_dir}"],
        check=False, capture_output=True, text=True, timeout=timeout,
    )
    assert result.returncode == 0, result.stderr
    metrics = json.loads((run_dir / "metrics.json").read_text())
    episodes = [json.loads(line) for line in (run_dir / "episodes.jsonl").read_text().splitlines()]
    return metrics, episodes


def evaluate(run_dir: Path, *overrides: str) -> tuple[dict, list[dict]]:
    return run_evaluation(run_dir, *FAST, *overrides)


@pytest.mark.parametrize(("task", "score", "text"), [("iqa", "accuracy", "question"), ("vsp", "success", "task")])
def test_run_writes_metrics_and_episodes(tmp_path: Path, task: str, score: str, text: str) -> None:
    metrics, episodes = evaluate(tmp_path, f"task={task}", "eval.episodes=2")
    for key in ("task", "controller", "perception", "navigation", "split", "appearance", "episodes", score,
                "episode_length", "spl", "sspl"):
        assert key in metrics, key
    assert (metrics["task"], metrics["controller"], metrics["split"], metrics["episodes"]) == (task, "random", "unseen", 2)
    assert len(episodes) == 2
    for episode in episodes:
        assert episode["scene"] in {f"FloorPlan{i}" for i in range(1, 6)}
        for key in ("seed", text, "answer", "truth", "success", "length", "shortest_path_length", "controllers"):
            assert key in episode, key
    assert metrics["episode_length"] == sum(e["length"] for e in episodes) / 2


def test_seeded_evaluation_is_reproducible(tmp_path: Path) -> None:
    first = evaluate(tmp_path / "a", "task=iqa", "eval.episodes=2", "seed=3")[1]
    second = evaluate(tmp_path / "b", "task=iqa", "eval.episodes=2", "seed=3")[1]
    strip = [{k: v for k, v in e.items() if k != "seconds"} for e in first]
    assert strip == [{k: v for k, v in e.items() if k != "seconds"} for e in second]


def test_workers_give_the_same_results_as_one_process(tmp_path: Path) -> None:
    serial = evaluate(tmp_path / "serial", "task=vsp", "eval.episodes=2")[1]
    parallel = evaluate(tmp_path / "parallel", "task=vsp", "eval.episodes=2", "eval.workers=2")[1]
    strip = lambda runs: [{k: v for k, v in e.items() if k != "seconds"} for e in runs]
    assert strip(serial) == strip(parallel)


def test_reference_from_reuses_an_earlier_runs_reference_and_baseline(tmp_path: Path) -> None:
    _, earlier = evaluate(tmp_path / "earlier", "task=vsp", "eval.episodes=2")
    # Language Only as the reference would give l_i = 0: reused rows show it was not run.
    metrics, reused = evaluate(tmp_path / "reused", "task=vsp", "eval.episodes=2",
                               "controller@eval.reference=language_only", f"eval.reference_from={tmp_path / 'earlier'}")
    keys = ("shortest_path_length", "reference_success", "baseline_success")
    assert [[e[k] for k in keys] for e in reused] == [[e[k] for k in keys] for e in earlier]
    assert metrics["reference_from"] == str(tmp_path / "earlier")


@pytest.mark.parametrize(("overrides", "message"), [
    (["eval.reference_from=/nowhere"], "eval.reference_from=/nowhere: no episodes.jsonl there"),
    (["seed=5"], "2 of the 2 episodes are not in episodes.jsonl"),
])
def test_reference_from_must_hold_the_same_episodes(tmp_path: Path, overrides: list[str], message: str) -> None:
    evaluate(tmp_path / "earlier", "task=iqa", "eval.episodes=2")
    command = [sys.executable, "-m", "hiprl", *FAST, "task=iqa", "eval.episodes=2",
               f"eval.reference_from={tmp_path / 'earlier'}", *overrides, f"hydra.run.dir={tmp_path / 'run'}"]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=300)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], result.stderr


def test_an_interrupted_run_resumes_with_the_results_it_kept(tmp_path: Path) -> None:
    """Run 3 episodes, then leave the directory as a run stopped after episode 1 would (its
    result marked), with a half-written last line: the rerun keeps episode 1 as it was and
    runs only the others; a partial file of another config is ignored."""
    run_dir = tmp_path / "run"
    _, full = evaluate(run_dir, "task=iqa", "eval.episodes=3")
    fingerprint = run_fingerprint(OmegaConf.load(run_dir / ".hydra" / "config.yaml"))
    kept = {**full[1], "length": 9999}
    partial = run_dir / "episodes.partial.jsonl"
    partial.write_text(json.dumps({"config_sha256": fingerprint}) + "\n" + json.dumps({"index": 1, **kept}) + "\n"
                       + '{"index": 2, "sce')
    (run_dir / "metrics.json").unlink()
    metrics, resumed = evaluate(run_dir, "task=iqa", "eval.episodes=3", "eval.workers=2")
    assert metrics["resumed_episodes"] == 1
    assert resumed[1]["length"] == 9999
    strip = lambda e: {k: v for k, v in e.items() if k != "seconds"}
    assert [strip(resumed[0]), strip(resumed[2])] == [strip(full[0]), strip(full[2])]
    assert not partial.exists()
    partial.write_text(json.dumps({"config_sha256": "another config"}) + "\n" + json.dumps({"index": 1, **kept}) + "\n")
    metrics, again = evaluate(run_dir, "task=iqa", "eval.episodes=3")
    assert metrics["resumed_episodes"] == 0 and strip(again[1]) == strip(full[1])


def test_episodes_run_with_torch_on_one_thread(monkeypatch) -> None:
    """Evaluation workers are the parallelism: workers with a torch thread per core each made the
    learned detector 10 times slower on a busy machine, and its predictions change in the last
    bit with the thread count. Episodes run on one thread, in a worker process and in the
    evaluating process, which gets its own count back afterwards."""
    import torch

    from hiprl.runner import evaluate as evaluation

    class CountingWorker:
        def __init__(self, cfg, reference_rows=None, agent=None):
            pass

        def run(self, episode):
            return {"episode": episode, "threads": torch.get_num_threads()}

    monkeypatch.setattr(evaluation, "EpisodeWorker", CountingWorker)
    cfg = OmegaConf.create({"eval": {"backend": "local", "workers": 1}})
    threads = torch.get_num_threads()
    try:
        torch.set_num_threads(2)
        results = [result for _, result in evaluation.iter_results(cfg, ["a", "b"])]
        assert [result["threads"] for result in results] == [1, 1]
        assert torch.get_num_threads() == 2
        evaluation._init_worker(OmegaConf.to_yaml(cfg), None)  # what a worker process starts with
        assert evaluation._run_in_worker("c")["threads"] == 1
    finally:
        torch.set_num_threads(threads)
        evaluation._worker = None


def test_episodes_in_this_process_reuse_the_controller_already_built(monkeypatch) -> None:
    """The evaluating process builds its controller first (a bad checkpoint fails before episodes
    are drawn); with one worker that controller runs the episodes instead of a second copy."""
    from hiprl.runner import evaluate as evaluation

    built = []
    monkeypatch.setattr(evaluation, "build_agent", lambda node, cfg: built.append(node) or f"agent of {node}")
    monkeypatch.setattr(evaluation, "build", lambda node, **kwargs: None)
    cfg = OmegaConf.create({"eval": {"backend": "local", "workers": 1}, "controller": "hiprl", "task": "iqa"})
    worker = evaluation.EpisodeWorker(cfg, reference_rows={}, agent="agent built before")
    assert worker.agent == "agent built before" and built == []
    assert evaluation.EpisodeWorker(cfg, reference_rows={}).agent == "agent of hiprl"
