"""EQA through the app end to end: `python -m hiprl task=eqa perception=gt` evaluates HIP-RL with
the shipped Meta-Controller (hiprl/learning/checkpoints/hiprl_eqa.pt), and `mode=train task=eqa`
trains one that the EQA controller loads.

Both are marked slow: a run draws its episodes through EQA's entropy filter, which generates
all 648 training houses (about 25 CPU seconds, most of each test).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf
from test_evaluate import run_evaluation

from hiprl.artifacts import CheckpointError
from hiprl.learning.a3c import CURVE_FIELDS
from hiprl.learning.agents import HiprlAgent, shipped_checkpoint
from hiprl.learning.checkpoint import load_checkpoint
from hiprl.learning.hierarchical_env import DIRECT_CONTROLLERS
from hiprl.learning.task_interface import task_interface
from hiprl.runner.evaluate import EpisodeWorker, one_torch_thread
from hiprl.runner.references import episode_key
from hiprl.sim.house import HouseSimulator
from hiprl.tasks.eqa import ANSWER_VOCABULARY, eqa_episode
from hiprl.tasks.task import EQATask

EQA = task_interface("eqa")


def without_seconds(row: dict) -> dict:
    return {k: v for k, v in row.items() if k != "seconds"}


@pytest.mark.slow
def test_hiprl_answers_eqa_end_to_end_with_the_shipped_checkpoint(tmp_path: Path) -> None:
    assert shipped_checkpoint("hiprl", "eqa").is_file()
    metrics, episodes = run_evaluation(tmp_path, "task=eqa", "perception=gt", "eval.episodes=2", "eval.workers=1",
                                       "eval.progress=false")
    assert (metrics["task"], metrics["controller"], metrics["perception"], metrics["split"]) == (
        "eqa", "hiprl", "gt", "unseen")
    assert metrics["episodes"] == len(episodes) == 2 and metrics["resumed_episodes"] == 0
    assert metrics["accuracy"] == sum(e["success"] for e in episodes) / 2
    assert not (tmp_path / "episodes.partial.jsonl").exists()
    for row in episodes:
        assert row["scene"].startswith("house-unseen-")
        # The truth is the house's: the same question asked from the same start, built here.
        episode = eqa_episode(row["scene"], row["question"], seed=row["seed"])
        assert row["truth"] == episode.answer
        assert row["answer"] in ANSWER_VOCABULARY  # the Stopper answered, in EQA's words
        assert row["success"] == (row["answer"] == row["truth"])
        assert row["length"] > 0 and set(row["controllers"]) <= set(DIRECT_CONTROLLERS)

    # The run's controller left its checkpoint unset; naming the shipped one gives the same
    # episodes, so that is the one it loaded (reference and baseline reused from the run's rows).
    cfg = OmegaConf.load(tmp_path / ".hydra" / "config.yaml")
    assert cfg.controller._target_ == "hiprl.learning.agents.HiprlAgent" and cfg.controller.checkpoint is None
    cfg.controller.checkpoint = str(shipped_checkpoint("hiprl", "eqa"))
    rows = {episode_key(row["scene"], row["seed"], row["question"]): row for row in episodes}
    worker = EpisodeWorker(cfg, reference_rows=rows)
    try:
        with one_torch_thread():
            again = [worker.run(eqa_episode(row["scene"], row["question"], seed=row["seed"])) for row in episodes]
    finally:
        worker.simulator.close()
        worker.agent.planner.close()
    assert [without_seconds(row) for row in again] == [without_seconds(row) for row in episodes]


@pytest.mark.slow
def test_training_on_eqa_writes_a_checkpoint_the_eqa_controller_loads(tmp_path: Path) -> None:
    """A3C for a handful of hierarchical steps in one process, episodes cut to 3 decisions so that
    some end and the learning curve gets rows."""
    command = [sys.executable, "-m", "hiprl", "mode=train", "task=eqa", "controller=hiprl", "simulator.width=32",
               "simulator.height=32", "+mode.a3c.total_steps=6", "+mode.a3c.workers=1", "+mode.a3c.rollout_steps=3",
               "+mode.a3c.log_every=1", "+mode.a3c.progress=false", "+mode.environment.max_hierarchical_steps=3",
               f"hydra.run.dir={tmp_path}"]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "training.json").read_text())
    assert (summary["kind"], summary["task"]) == ("hiprl", "eqa")
    assert summary["hierarchical_steps"] >= 6 and summary["episodes"] >= 1
    assert Path(summary["checkpoint"]) == tmp_path / "checkpoint.pt"

    trained = load_checkpoint(tmp_path, task="eqa", kind="hiprl")
    assert int(trained["counters"][0]) == summary["hierarchical_steps"]
    with pytest.raises(CheckpointError, match="was trained for task=eqa, not iqa"):
        load_checkpoint(tmp_path, task="iqa", kind="hiprl")
    # The EQA controller loads it as controller.checkpoint=... would, and acts with it in a house.
    agent = HiprlAgent(checkpoint=str(tmp_path / "checkpoint.pt"), task="eqa", max_hierarchical_steps=3)
    policy = agent.policy("eqa")
    assert policy.actions == DIRECT_CONTROLLERS
    assert policy.config.answers == EQA.answers and policy.config.map_channels == EQA.map_channels
    episode = eqa_episode("house-unseen-1", "what color is the shower?", seed=3)
    try:
        with HouseSimulator(episode.house) as house:
            outcome = agent.run_episode(house, EQATask(), episode)
    finally:
        agent.planner.close()
    assert outcome.answer is None or outcome.answer in ANSWER_VOCABULARY
    assert len(outcome.trace) <= 3  # the controllers it ran; a Stopper decision adds none

    curve = [json.loads(line) for line in (tmp_path / "learning_curve.jsonl").read_text().splitlines()]
    assert curve and all(tuple(row) == CURVE_FIELDS for row in curve)
    steps = [row["hierarchical_steps"] for row in curve]
    assert steps == sorted(set(steps)) and steps[-1] <= summary["hierarchical_steps"]
    assert [row["episodes"] for row in curve] == list(range(1, len(curve) + 1))  # a row per episode (log_every=1)
    assert all(row["answer_loss"] is not None for row in curve)  # EQA's answer head is trained
    assert len((tmp_path / "learning_curve.csv").read_text().splitlines()) == len(curve) + 1  # and its header
