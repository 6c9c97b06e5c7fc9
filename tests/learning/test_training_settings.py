"""`mode=train`: conf/learning/*.yaml read into the typed sections, bad values failing in
one line before any training starts, and a warm-started run end to end in a real room."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from hiprl.errors import ConfigError
from hiprl.learning.hierarchical_env import DIRECT_CONTROLLERS
from hiprl.learning.imitation import ImitationConfig
from hiprl.learning.training import TrainingSettings


def test_the_shipped_settings_load_into_their_sections():
    settings = TrainingSettings.load("hiprl")
    assert settings.environment.controllers == DIRECT_CONTROLLERS
    assert settings.imitation == ImitationConfig(episodes=0)  # A3C alone, as the paper trains
    network = settings.network_config("iqa")
    assert network.answer_head and network.actions == DIRECT_CONTROLLERS
    assert not settings.network_config("vsp").answer_head


def test_overrides_reach_nested_sections():
    settings = TrainingSettings.load("hiprl", overrides={
        "a3c": {"learning_rate": 3e-4}, "imitation": {"episodes": 50},
        "environment": {"controllers": ["planner", "explorer", "stopper"], "episode": {"rewards": {"time_penalty": 0.01}}},
    })
    assert settings.a3c.learning_rate == 3e-4 and settings.imitation.episodes == 50
    assert settings.environment.controllers == ("planner", "explorer", "stopper")
    assert settings.environment.episode.rewards.time_penalty == 0.01
    assert settings.network_config("vsp").actions == ("planner", "explorer", "stopper")


@pytest.mark.parametrize(("kind", "overrides", "message"), [
    ("hiprl", {"imitation": {"episode": 5}}, "imitation.episode: unknown key"),
    ("hiprl", {"a3c": {"workers": 0}}, "a3c.workers=0"),
    ("hiprl", {"network": {"actions": ["planner"]}}, "network.actions: unknown or derived key"),
    ("hiprl", {"environment": {"controllers": ["planner", "explorer"]}}, "needs the stopper"),
    ("learning_only", {"imitation": {"episodes": 5}}, "warm start is for HIP-RL"),
    ("oracle", {}, "trains controller=hiprl or controller=learning_only"),
])
def test_bad_settings_fail_in_one_line(kind, overrides, message):
    with pytest.raises(ConfigError, match=message) as error:
        TrainingSettings.load(kind, overrides=overrides)
    assert "\n" not in str(error.value)


def test_a_bad_training_override_stops_the_command_before_it_trains(tmp_path):
    command = [sys.executable, "-m", "hiprl", "mode=train", "task=vsp", "+mode.imitation.epochs=0",
               f"hydra.run.dir={tmp_path}"]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == ["hiprl: error: imitation.epochs=0: must be at least 1"]
    assert not (tmp_path / "checkpoint.pt").exists()


def test_a_warm_started_run_clones_then_trains_and_keeps_the_cloned_policy(tmp_path):
    from hiprl.learning.checkpoint import load_checkpoint
    from hiprl.learning.policy import load_policy

    command = [sys.executable, "-m", "hiprl", "mode=train", "task=vsp", "controller=hiprl", "simulator.width=32",
               "simulator.height=32", "+mode.imitation.episodes=2", "+mode.imitation.epochs=1",
               "+mode.a3c.total_steps=3", "+mode.a3c.workers=1", "+mode.a3c.progress=false",
               f"hydra.run.dir={tmp_path}"]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "imitation.json").read_text())
    assert summary["episodes"] == 2 and summary["hierarchical_steps"] >= 4  # at least scanner, planner, stopper...
    assert [epoch["epoch"] for epoch in summary["epochs"]] == [1]
    assert load_policy(tmp_path / "imitation.pt", task="vsp", kind="hiprl").actions == DIRECT_CONTROLLERS
    trained = load_checkpoint(tmp_path, task="vsp", kind="hiprl")
    assert int(trained["counters"][0]) >= 3 and trained["metadata"]["imitation"]["episodes"] == 2


def test_a_fine_tuned_run_starts_from_the_given_network_with_its_own_count(tmp_path):
    from hiprl.learning.agents import shipped_checkpoint
    from hiprl.learning.checkpoint import load_checkpoint

    source = shipped_checkpoint("hiprl", "vsp")
    command = [sys.executable, "-m", "hiprl", "mode=train", "task=vsp", "controller=hiprl", "simulator.width=32",
               "simulator.height=32", f"mode.init_from={source}", "+mode.a3c.total_steps=3",
               "+mode.a3c.workers=1", "+mode.a3c.progress=false", f"hydra.run.dir={tmp_path}"]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    trained = load_checkpoint(tmp_path, task="vsp", kind="hiprl")
    assert trained["metadata"]["init_from"] == str(source)
    assert 3 <= int(trained["counters"][0]) < 100  # its own count, not the source's 120,000 steps
    start = load_checkpoint(source, task="vsp", kind="hiprl")["model"]
    # a few small updates away from the source, where a seeded initialisation is far from it
    moved = max(float((trained["model"][k] - start[k]).abs().max()) for k in start)
    assert 0 < moved < 0.05


@pytest.mark.parametrize(("overrides", "message"), [
    (["+mode.imitation.episodes=2"], "both initialise the network: choose one"),
    (["task=iqa"], "was trained for task=vsp, not iqa"),
])
def test_a_bad_fine_tuning_start_fails_in_one_line_before_training(tmp_path, overrides, message):
    from hiprl.learning.agents import shipped_checkpoint

    command = [sys.executable, "-m", "hiprl", "mode=train", "task=vsp", "controller=hiprl",
               f"mode.init_from={shipped_checkpoint('hiprl', 'vsp')}", *overrides, f"hydra.run.dir={tmp_path}"]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]
    assert not (tmp_path / "checkpoint.pt").exists()
