"""Hydra's launcher plugins (optional extras) run hiprl sweeps; a missing extra is one line."""

from __future__ import annotations

import importlib
import importlib.util
import json
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from hydra.errors import HydraException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from hiprl.errors import ConfigError
from hiprl.resources import CONF_DIR
from hiprl.runner import launchers
from hiprl.runner.launchers import LAUNCHERS, check_launcher, chosen_launchers

# The cheapest job there is: one IQA episode, random controllers, tiny frames.
FAST = ["task=iqa", "eval.episodes=1", "controller=random", "controller@eval.reference=random",
        "controller@eval.baseline=random", "simulator.width=32", "simulator.height=32",
        "eval.progress=false"]

# Each launcher config hiprl ships, its plugin's schema, and the extra that installs it.
SHIPPED = {
    "joblib": ("hydra_plugins.hydra_joblib_launcher.config", "JobLibLauncherConf", "joblib"),
    "submitit_local": ("hydra_plugins.hydra_submitit_launcher.config", "LocalQueueConf", "submitit"),
    "submitit_slurm": ("hydra_plugins.hydra_submitit_launcher.config", "SlurmQueueConf", "submitit"),
    "ray": ("hydra_plugins.hydra_ray_launcher._config", "RayLauncherConf", "ray"),
}


def test_every_shipped_launcher_config_is_a_known_launcher() -> None:
    shipped = {path.stem for path in (CONF_DIR / "hydra" / "launcher").glob("*.yaml")}
    assert shipped == set(SHIPPED)
    assert shipped <= set(LAUNCHERS)
    for name, (_, _, extra) in SHIPPED.items():
        assert LAUNCHERS[name].extra == extra


def test_launcher_choices_are_read_from_the_overrides() -> None:
    assert chosen_launchers(["task=iqa", "seed=1,2", "hydra/launcher=joblib"]) == ["joblib"]
    assert chosen_launchers(["hydra/launcher=submitit_local,ray"]) == ["submitit_local", "ray"]
    assert chosen_launchers(["hydra.launcher.n_jobs=2", "task=iqa", "seed=[1"]) == []


@pytest.mark.parametrize("name", sorted(LAUNCHERS))
def test_a_missing_extra_names_the_pip_install(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    hidden = set(LAUNCHERS[name].modules)
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda module, *args: None if module in hidden else find_spec(module, *args)
    )
    with pytest.raises(ConfigError) as raised:
        check_launcher(["task=iqa", "seed=0,1", f"hydra/launcher={name}"])
    message = str(raised.value)
    assert "\n" not in message
    assert f"hydra/launcher={name}" in message
    assert f"pip install 'hiprl[{LAUNCHERS[name].extra}]'" in message


def test_launchers_that_are_not_extras_are_left_to_hydra() -> None:
    check_launcher(["hydra/launcher=basic", "task=iqa"])
    check_launcher(["hydra/launcher=no_such_launcher"])  # Hydra lists the available options
    check_launcher([])


def test_the_app_reports_a_missing_extra_in_one_line() -> None:
    hide = "import sys; sys.modules['hydra_plugins.hydra_joblib_launcher'] = None; "
    run = "from hiprl.runner.app import main; main(sys.argv[1:])"
    result = subprocess.run(
        [sys.executable, "-c", hide + run, "-m", *FAST, "seed=0,1", "hydra/launcher=joblib"],
        check=False, capture_output=True, text=True, timeout=120,
    )
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("hiprl: error: hydra/launcher=joblib")
    assert "pip install 'hiprl[joblib]'" in lines[0]


@pytest.fixture
def compose_launcher(compose_app):
    def compose(*overrides: str) -> DictConfig:
        # pytest drops the warning filters a module installed while being collected; importing
        # launchers again installs its filter for this test, as `import hiprl.runner.app` does for a run.
        importlib.reload(launchers)
        return compose_app(*overrides, hydra_config=True)
    return compose


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_the_choice_is_our_config_under_the_plugins_schema(name: str, compose_launcher) -> None:
    module, schema, _ = SHIPPED[name]
    schema_class = getattr(pytest.importorskip(module), schema)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", append=True)  # after launchers' own filter
        cfg = compose_launcher(f"hydra/launcher={name}")
    assert not [w for w in caught if "ConfigStore schema" in str(w.message)]
    launcher = cfg.hydra.launcher
    typed = OmegaConf.get_type(launcher)  # Hydra's plugin scan may load the module a second time
    assert (typed.__module__, typed.__qualname__) == (module, schema)
    ours = OmegaConf.load(CONF_DIR / "hydra" / "launcher" / f"{name}.yaml")
    composed = OmegaConf.to_container(launcher, resolve=False)
    for key, value in OmegaConf.to_container(ours, resolve=False).items():
        assert composed[key] == value, key
    # The plugin's schema holds: its other keys are there, and a typo fails while composing.
    assert set(composed) == set(OmegaConf.to_container(OmegaConf.structured(schema_class), resolve=False))
    with pytest.raises((HydraException, OmegaConfBaseException)):
        compose_launcher(f"hydra/launcher={name}", "hydra.launcher.no_such_key=1")


def test_a_mistyped_launcher_value_fails_while_composing(compose_launcher) -> None:
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    assert compose_launcher("hydra/launcher=submitit_local", "hydra.launcher.timeout_min=5").hydra.launcher.timeout_min == 5
    with pytest.raises((HydraException, OmegaConfBaseException)):
        compose_launcher("hydra/launcher=submitit_local", "hydra.launcher.timeout_min=soon")


# Where each cluster launcher puts the cores one job holds, read from the launcher itself.
RESERVED_CORES = {
    "submitit_slurm": lambda launcher: launcher.params["cpus_per_task"],
    "ray": lambda launcher: launcher.ray_cfg.remote.num_cpus,
}


@pytest.mark.parametrize("name", sorted(RESERVED_CORES))
def test_cluster_launchers_reserve_a_core_per_eval_worker(name: str, compose_launcher) -> None:
    pytest.importorskip(SHIPPED[name][0])
    launcher = instantiate(compose_launcher(f"hydra/launcher={name}", "eval.workers=3").hydra.launcher)
    assert RESERVED_CORES[name](launcher) == 3


def sweep(tmp_path: Path, launcher: str, *overrides: str) -> subprocess.CompletedProcess:
    """A two-job sweep (seeds 0 and 1) through `launcher` into tmp_path; each job's metrics.json is there."""
    command = [sys.executable, "-m", "hiprl", "-m", *FAST, "seed=0,1", f"hydra/launcher={launcher}",
               f"hydra.sweep.dir={tmp_path}", *overrides]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    metrics = [json.loads(path.read_text()) for path in sorted(tmp_path.glob("*/metrics.json"))]
    assert sorted(m["seed"] for m in metrics) == [0, 1]
    assert all(m["task"] == "iqa" and m["episodes"] == 1 for m in metrics)
    assert "ConfigStore schema" not in result.stderr, (
        "Hydra's schema-matching warning reached a job: hiprl.runner.app must import hiprl.runner.launchers "
        "and keep its task function picklable by reference (see hiprl/runner/launchers.py)"
    )
    return result


def test_a_sweep_runs_through_joblib(tmp_path: Path) -> None:
    pytest.importorskip("hydra_plugins.hydra_joblib_launcher")
    result = sweep(tmp_path, "joblib", "hydra.launcher.n_jobs=2")
    assert "Joblib.Parallel(n_jobs=2" in result.stdout


def test_a_sweep_runs_through_submitits_local_executor(tmp_path: Path) -> None:
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher")
    sweep(tmp_path, "submitit_local", "hydra.launcher.timeout_min=10")
    assert len(list((tmp_path / ".submitit").glob("*/*_result.pkl"))) == 2


def test_a_sweep_runs_through_ray_on_a_local_instance(tmp_path: Path) -> None:
    pytest.importorskip("hydra_plugins.hydra_ray_launcher")
    result = sweep(tmp_path, "ray", "hydra.launcher.ray.init.num_cpus=2")
    assert "Started a local Ray instance" in result.stdout + result.stderr
