"""The Hydra app rejects bad command lines in one line, before any work starts."""

from __future__ import annotations

import subprocess
import sys

import pytest

from hiprl.errors import HiprlError
from hiprl.resources import CONF_DIR
from hiprl.runner.app import check_command_line


def run_hiprl(*args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "hiprl", *args]
    return subprocess.run(command, check=False, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(
    ("overrides", "names"),
    [
        (["tsk=vsp"], "tsk"),
        (["task=vsq"], "vsq"),
        (["seeed=3"], "seeed"),
        (["seed=abc"], "seed"),
        (["split=test"], "split"),
        (["eval.episods=3"], "episods"),
        (["eval.episodes=0"], "eval.episodes"),
        (["simulator.widht=64"], "widht"),
        (["simulator.width=big"], "simulator.width"),
        (["perception=learned", "perception.min_scor=0.3"], "min_scor"),
    ],
)
def test_bad_override_fails_in_one_line_naming_it(overrides: list[str], names: str) -> None:
    with pytest.raises(HiprlError) as raised:
        check_command_line(overrides)
    message = str(raised.value)
    assert "\n" not in message
    assert names in message


def test_sweep_checks_every_job_before_running() -> None:
    with pytest.raises(HiprlError, match="vsq"):
        check_command_line(["-m", "task=iqa,vsq"])


def test_command_line_error_is_one_line_on_stderr() -> None:
    result = run_hiprl("task=vsq")
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hiprl: error:") and "vsq" in lines[0]


def test_cfg_job_prints_composed_config() -> None:
    result = run_hiprl("--cfg", "job", "task=iqa", "seed=7")
    assert result.returncode == 0, result.stderr
    assert "seed: 7" in result.stdout
    assert "split: unseen" in result.stdout


@pytest.mark.parametrize("controller", sorted(p.stem for p in (CONF_DIR / "controller").glob("*.yaml")))
def test_every_controller_option_validates(controller: str) -> None:
    check_command_line([f"controller={controller}", "task=iqa"])


def test_a_scripted_controller_typo_fails_before_running() -> None:
    with pytest.raises(HiprlError, match="controller.rounds"):
        check_command_line(["controller=scripted", "controller.rounds=two"])
    with pytest.raises(HiprlError, match="controller.round"):
        check_command_line(["controller=scripted", "controller.round=2"])


def test_eqa_brings_its_houses(tmp_path) -> None:
    result = run_hiprl("--cfg", "job", "task=eqa", "controller=planner_only")
    assert result.returncode == 0, result.stderr
    assert "_target_: hiprl.sim.house.HouseSimulator" in result.stdout
    assert "_target_: hiprl.tasks.task.EQATask" in result.stdout
    check_command_line(["task=eqa", "controller=planner_only"])
    for overrides, names in ((["controller=planner_only", "task.question_type=where"], "task.question_type"),
                             (["controller=learning_only"], "mode=train task=eqa controller=learning_only")):
        result = run_hiprl("task=eqa", *overrides, "hydra.run.dir=" + str(tmp_path / "run"))
        lines = result.stderr.strip().splitlines()
        assert result.returncode == 2 and len(lines) == 1 and names in lines[0], result.stderr
