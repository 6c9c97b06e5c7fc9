"""A3C's update rule, checkpoints, resume and evaluation from a checkpoint, on a tiny
contextual bandit (the trainer's machinery, not the kitchen)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch
from bandit_env import IMAGE_SIZE, BanditEnv, BanditFactory

from hiprl.artifacts import CheckpointError
from hiprl.learning.a3c import A3CConfig, train
from hiprl.learning.checkpoint import load_checkpoint
from hiprl.learning.network import NetworkConfig
from hiprl.learning.policy import load_policy, run_episode
from hiprl.learning.vocabulary import default_vocabulary

HERE = Path(__file__).resolve().parent
TINY = {"image_size": IMAGE_SIZE, "map_conv_channels": (8,), "image_conv_channels": (8,), "word_dim": 8,
        "text_dim": 8, "attention_dim": 8, "image_gru_dim": 8, "hidden_dim": 16}


def network_config() -> NetworkConfig:
    return NetworkConfig(actions=BanditEnv.actions, vocabulary_size=len(default_vocabulary()),
                         map_channels=BanditEnv.map_channels, answer_head=False, **TINY)


def a3c_config(**changes) -> A3CConfig:
    values = {"total_steps": 300, "workers": 1, "rollout_steps": 2, "learning_rate": 3e-3, "checkpoint_every": 40,
              "log_every": 25, "progress": False}
    return A3CConfig(**{**values, **changes})


def run(run_dir: Path, factory: BanditFactory | None = None, **changes):
    return train(network_config(), default_vocabulary(), a3c_config(**changes), factory or BanditFactory(), run_dir,
                 task="vsp")


def test_training_lifts_success_above_chance(tmp_path):
    result = run(tmp_path)
    assert result.curve[0]["success"] < 0.8  # chance is 0.5
    assert result.curve[-1]["success"] >= 0.9
    assert result.curve[-1]["return"] > result.curve[0]["return"]


def test_two_worker_processes_learn_and_count_every_step(tmp_path):
    result = run(tmp_path, workers=2, total_steps=200)
    assert result.hierarchical_steps >= 200
    assert result.episodes == result.hierarchical_steps  # one-step episodes
    assert result.curve[-1]["success"] > 0.8


def test_curves_are_logged_against_both_step_counts(tmp_path):
    result = run(tmp_path, factory=BanditFactory(length=3), total_steps=120)
    header = (tmp_path / "learning_curve.csv").read_text().splitlines()[0].split(",")
    assert {"hierarchical_steps", "environment_steps", "success", "return"} <= set(header)
    steps = [row["hierarchical_steps"] for row in result.curve]
    assert steps == sorted(steps) and len(steps) == len((tmp_path / "learning_curve.jsonl").read_text().splitlines())


def _train_in_subprocess(run_dir: Path, total_steps: int) -> subprocess.Popen:
    code = (
        "import sys; from pathlib import Path; sys.path.insert(0, sys.argv[1]);"
        "from test_a3c import run; from bandit_env import BanditFactory;"
        "run(Path(sys.argv[2]), factory=BanditFactory(length=3), total_steps=int(sys.argv[3]))"
    )
    return subprocess.Popen([sys.executable, "-c", code, str(HERE), str(run_dir), str(total_steps)],
                            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})


def test_a_killed_run_resumes_where_its_checkpoint_left_off(tmp_path):
    total = 400
    uninterrupted = run(tmp_path / "uninterrupted", factory=BanditFactory(length=3), total_steps=total)

    killed_dir = tmp_path / "killed"
    process = _train_in_subprocess(killed_dir, total_steps=100_000)
    deadline = time.monotonic() + 60
    while not (killed_dir / "checkpoint.pt").is_file() or load_checkpoint(killed_dir)["counters"][0] < 120:
        assert time.monotonic() < deadline and process.poll() is None, "training never checkpointed"
        time.sleep(0.1)
    process.send_signal(signal.SIGKILL)
    process.wait()
    saved = load_checkpoint(killed_dir)
    assert 0 < saved["counters"][0] < total

    # Resuming to the step it reached changes nothing: same step, same optimiser state.
    copy_dir = tmp_path / "copy"
    shutil.copytree(killed_dir, copy_dir)
    run(copy_dir, factory=BanditFactory(length=3), total_steps=int(saved["counters"][0]))
    again = load_checkpoint(copy_dir)
    assert torch.equal(again["counters"], saved["counters"])
    for key, state in saved["optimizer"]["state"].items():
        for name, tensor in state.items():
            assert torch.equal(again["optimizer"]["state"][key][name], tensor)

    # Resuming to the end gives exactly the uninterrupted run: nothing was lost.
    resumed = run(killed_dir, factory=BanditFactory(length=3), total_steps=total)
    assert resumed.hierarchical_steps == uninterrupted.hierarchical_steps
    final, reference = load_checkpoint(killed_dir), load_checkpoint(uninterrupted.checkpoint)
    for name, tensor in reference["model"].items():
        assert torch.equal(final["model"][name], tensor), name
    assert [r["success"] for r in resumed.curve] == [r["success"] for r in uninterrupted.curve]


def test_resume_refuses_a_different_network(tmp_path):
    run(tmp_path, total_steps=20)
    other = NetworkConfig(**{**network_config().to_dict(), "hidden_dim": 32})
    with pytest.raises(CheckpointError, match="hidden_dim"):
        train(other, default_vocabulary(), a3c_config(total_steps=40), BanditFactory(), tmp_path, task="vsp")


def test_evaluation_from_a_checkpoint_is_reproducible(tmp_path):
    result = run(tmp_path, factory=BanditFactory(length=3), total_steps=200)
    env = BanditEnv(length=3)
    episodes = BanditFactory(seed=1)
    outcomes = []
    for _ in range(2):
        policy = load_policy(result.checkpoint, task="vsp", kind="hiprl")
        outcomes.append([run_episode(env, policy, episodes.episode(0, i)) for i in range(10)])
    assert outcomes[0] == outcomes[1]
    sampled = [[run_episode(env, load_policy(tmp_path, greedy=False, seed=3), episodes.episode(0, i))
                for i in range(10)] for _ in range(2)]
    assert sampled[0] == sampled[1]


def test_a_missing_checkpoint_says_how_to_train_one(tmp_path):
    with pytest.raises(CheckpointError) as error:
        load_policy(tmp_path / "nowhere.pt", task="vsp", kind="hiprl")
    message = str(error.value)
    assert "\n" not in message and "python -m hiprl mode=train task=vsp controller=hiprl" in message


def test_a_checkpoint_for_another_task_or_file_is_refused(tmp_path):
    result = run(tmp_path, total_steps=10)
    with pytest.raises(CheckpointError, match="task=vsp, not iqa"):
        load_policy(result.checkpoint, task="iqa")
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a checkpoint")
    with pytest.raises(CheckpointError, match="cannot read"):
        load_policy(garbage)


def test_a_time_limit_stops_training_with_a_checkpoint(tmp_path):
    result = run(tmp_path, factory=BanditFactory(length=3), total_steps=10**9, time_limit_s=1.0)
    assert 0 < result.hierarchical_steps < 10**9
    assert int(load_checkpoint(tmp_path)["counters"][0]) == result.hierarchical_steps


def test_a_fresh_run_starts_from_the_weights_it_is_given(tmp_path):
    from hiprl.learning.network import MetaControllerNetwork

    torch.manual_seed(123)
    warm = MetaControllerNetwork(network_config()).state_dict()
    # A learning rate too small to move anything: the weights trained are the ones given.
    train(network_config(), default_vocabulary(), a3c_config(total_steps=5, learning_rate=1e-12), BanditFactory(),
          tmp_path / "warm", task="vsp", initial_weights=warm)
    started_warm = load_checkpoint(tmp_path / "warm")["model"]
    assert all(torch.allclose(started_warm[name], tensor, atol=1e-6) for name, tensor in warm.items())
    run(tmp_path / "cold", total_steps=5, learning_rate=1e-12)
    started_cold = load_checkpoint(tmp_path / "cold")["model"]
    assert not all(torch.allclose(started_cold[name], tensor, atol=1e-6) for name, tensor in warm.items())


def test_demonstrations_are_the_same_from_one_worker_or_two():
    from bandit_env import BanditTeacher

    from hiprl.learning.imitation import collect_demonstrations

    factory = BanditFactory(length=2)
    one = collect_demonstrations(factory, BanditTeacher, count=5, workers=1)
    two = collect_demonstrations(factory, BanditTeacher, count=5, workers=2)
    assert [(d.actions, d.rewards) for d in one] == [(d.actions, d.rewards) for d in two]
    assert all(d.outcome.success for d in one) and len(one) == 5
