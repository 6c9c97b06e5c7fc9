"""A3C's Ray backend (`a3c.backend=ray`) on a local Ray instance, on the tiny bandit of
test_a3c: one Ray worker trains step-for-step as one local worker, checkpoints resume across
backends, several Ray workers learn and count every step, and bad settings fail in one line.
Each Ray run starts its actors' processes (torch's import is most of it), so there are few."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest
import torch
from bandit_env import BanditEnv, BanditFactory
from test_a3c import a3c_config, network_config, run

from hiprl.errors import ConfigError
from hiprl.learning.a3c import A3CConfig, train
from hiprl.learning.checkpoint import load_checkpoint
from hiprl.learning.network import NetworkConfig
from hiprl.learning.training import TrainingSettings
from hiprl.learning.vocabulary import default_vocabulary

HERE = Path(__file__).resolve().parent
EPISODES = BanditFactory(length=2)  # with rollout_steps=2, every update ends an episode
WINDOWS = {"log_every": 5}  # 30 steps are 3 whole curve rows: a resumed run's rows are the uninterrupted run's


@pytest.fixture(scope="module")
def ray_instance():
    """A small local Ray instance that the trainer joins (it leaves it running). Its workers
    import bandit_env from this folder, as the test process does."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, runtime_env={"env_vars": {"PYTHONPATH": str(HERE)}})
    yield ray
    ray.shutdown()


def _without_wall_time(curve: list[dict]) -> list[dict]:
    return [{k: v for k, v in row.items() if k != "wall_seconds"} for row in curve]


def assert_same_training(a: Path, b: Path) -> None:
    first, second = load_checkpoint(a), load_checkpoint(b)
    assert torch.equal(first["counters"], second["counters"])
    assert torch.equal(first["worker_counters"], second["worker_counters"])
    for name, tensor in first["model"].items():
        assert torch.equal(second["model"][name], tensor), name
    for key, state in first["optimizer"]["state"].items():
        for name, tensor in state.items():
            assert torch.equal(second["optimizer"]["state"][key][name], tensor), (key, name)


def test_one_ray_worker_trains_as_one_local_worker_and_checkpoints_resume_across_backends(tmp_path, ray_instance):
    """Ray for 30 steps, then local to 60 (and local, then Ray) is step-for-step 60 local steps."""
    local = {steps: run(tmp_path / f"local{steps}", factory=EPISODES, total_steps=steps, **WINDOWS) for steps in (30, 60)}
    on_ray = run(tmp_path / "ray_then_local", factory=EPISODES, total_steps=30, backend="ray", **WINDOWS)
    assert (on_ray.hierarchical_steps, on_ray.updates, on_ray.episodes) == (30, 15, 15)
    assert_same_training(on_ray.checkpoint, local[30].checkpoint)
    assert _without_wall_time(on_ray.curve) == _without_wall_time(local[30].curve)
    resumed = run(tmp_path / "ray_then_local", factory=EPISODES, total_steps=60, **WINDOWS)
    assert_same_training(resumed.checkpoint, local[60].checkpoint)
    assert _without_wall_time(resumed.curve) == _without_wall_time(local[60].curve)

    shutil.copytree(tmp_path / "local30", tmp_path / "local_then_ray")
    resumed = run(tmp_path / "local_then_ray", factory=EPISODES, total_steps=60, backend="ray", **WINDOWS)
    assert_same_training(resumed.checkpoint, local[60].checkpoint)
    assert _without_wall_time(resumed.curve) == _without_wall_time(local[60].curve)
    assert (tmp_path / "local_then_ray" / "learning_curve.csv").read_text().splitlines()[0] == \
        (tmp_path / "local60" / "learning_curve.csv").read_text().splitlines()[0]


def test_two_ray_workers_learn_and_count_every_step(tmp_path, ray_instance):
    result = run(tmp_path, workers=2, total_steps=200, backend="ray")
    assert result.hierarchical_steps >= 200
    assert result.episodes == result.hierarchical_steps == result.updates  # one-step episodes
    saved = load_checkpoint(result.checkpoint)
    assert saved["worker_counters"].shape == (2, 2) and all(saved["worker_counters"][:, 1] > 0)  # both updated
    assert result.curve[-1]["success"] > 0.8


def test_an_error_in_a_ray_worker_is_the_local_backends_one_line(tmp_path, ray_instance):
    other = NetworkConfig(**{**network_config().to_dict(), "actions": ("a", "b", "c")})
    with pytest.raises(ConfigError, match="the training environment has") as error:
        train(other, default_vocabulary(), a3c_config(total_steps=10, backend="ray"), BanditFactory(), tmp_path,
              task="vsp")
    assert "\n" not in str(error.value)


def test_an_unknown_backend_fails_in_one_line():
    with pytest.raises(ConfigError, match=r"^a3c.backend='spark': expected local or ray$"):
        TrainingSettings.load("hiprl", overrides={"a3c": {"backend": "spark"}})


def test_ray_without_the_package_names_the_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails, as when it is not installed
    with pytest.raises(ConfigError) as error:
        A3CConfig(backend="ray")
    message = str(error.value)
    assert "\n" not in message and message.startswith("a3c.backend=ray: Ray is not installed")
    assert "pip install 'hiprl[ray]'" in message
    assert BanditEnv.actions  # the bandit needs no Ray either
