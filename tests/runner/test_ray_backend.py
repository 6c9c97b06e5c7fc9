"""Evaluation on Ray (`eval.backend=ray`): the same episodes.jsonl and metrics.json as the local
backend, apart from timing, on a local Ray instance the run joins by its address; bad settings
fail in one line before any work starts."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf
from test_determinism import TIMING
from test_evaluate import FAST, run_evaluation

from hiprl.errors import HiprlError
from hiprl.runner.app import check_command_line
from hiprl.runner.evaluate import run_fingerprint

EPISODES = [*FAST, "task=iqa", "eval.episodes=3", "seed=2"]


@pytest.fixture(scope="module")
def ray_address():
    """The address of a small local Ray instance, for evaluations in other processes to join."""
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


def _without_timing(record: dict) -> list[tuple]:
    """A result's items in file order (so key order counts too), timing left out."""
    return [(k, v) for k, v in record.items() if k not in TIMING and not k.endswith("_seconds")]


def test_ray_evaluation_gives_the_local_backends_results(tmp_path: Path, ray_address: str) -> None:
    local = run_evaluation(tmp_path / "local", *EPISODES)
    on_ray = run_evaluation(tmp_path / "ray", *EPISODES, "eval.backend=ray", "eval.workers=2",
                            f"eval.ray_address={ray_address}")
    assert [_without_timing(e) for e in on_ray[1]] == [_without_timing(e) for e in local[1]]  # episodes.jsonl
    assert _without_timing(on_ray[0]) == _without_timing(local[0])  # metrics.json
    assert len(local[1]) == 3 and any(e["success"] for e in local[1]) and not all(e["success"] for e in local[1])
    # The backend and its address change no result, so they leave the run's fingerprint alone.
    configs = [OmegaConf.load(tmp_path / run / ".hydra" / "config.yaml") for run in ("local", "ray")]
    assert configs[1].eval.backend == "ray" and run_fingerprint(configs[0]) == run_fingerprint(configs[1])


@pytest.mark.parametrize(("overrides", "message"), [
    (["eval.backend=spark"], "eval.backend"),
    (["eval.backend=ray", "eval.ray_address=[1,2]"], "eval.ray_address"),
])
def test_a_bad_backend_setting_fails_while_composing(overrides: list[str], message: str) -> None:
    with pytest.raises(HiprlError) as error:
        check_command_line(overrides)
    assert "\n" not in str(error.value) and message in str(error.value)


def test_ray_without_the_package_names_the_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray fails, as when it is not installed
    with pytest.raises(HiprlError) as error:
        check_command_line(["eval.backend=ray"])
    message = str(error.value)
    assert "\n" not in message and message.startswith("eval.backend=ray: Ray is not installed")
    assert "pip install 'hiprl[ray]'" in message
