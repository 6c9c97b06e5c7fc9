"""The paper sweep (`+experiment=paper`): every job composes and validates, a rerun skips what is
complete, a failed job is recorded and the others go on; the quick option runs end to end."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from hiprl.errors import HiprlError
from hiprl.resources import CONF_DIR
from hiprl.runner.app import check_command_line
from hiprl.runner.paper import PAPER_EPISODES, sibling_reference, split_of
from hiprl.runner.sweep import DONE_FILE, job_is_complete
from hiprl.runner.validate import validate_config

JOBS_DIR = CONF_DIR / "experiment" / "paper_jobs"
JOBS = 30  # IQA 12, VSP 12, EQA 6
# What each job is, from its name: <task>/<split>_<controller>[_<level>].
LEVELS = {"learned": ("learned", "mapped"), "gt_det": ("gt", "mapped"), "gt_det_nav": ("gt", "gt")}


def swept_jobs(experiment: str = "paper") -> list[str]:
    cfg = OmegaConf.load(CONF_DIR / "experiment" / f"{experiment}.yaml")
    return [job.strip() for job in cfg.hydra.sweeper.params["+experiment/paper_jobs"].split(",")]


@pytest.fixture
def compose_job(compose_app):
    """A job as the sweep composes it: the swept job first, then the command line's experiment."""
    def compose(job: str, experiment: str = "paper"):
        return compose_app(f"+experiment/paper_jobs={job}", f"+experiment={experiment}", hydra_config=True)
    return compose


def test_the_sweep_lists_every_job_once_each_reference_before_its_users() -> None:
    files = sorted(str(path.relative_to(JOBS_DIR).with_suffix("")) for path in JOBS_DIR.rglob("*.yaml"))
    jobs = swept_jobs()
    assert sorted(jobs) == files and len(jobs) == len(set(jobs)) == JOBS
    for position, job in enumerate(jobs):
        task, name = job.split("/")
        split = name.split("_")[0]
        if not name.endswith("_reference"):
            assert jobs.index(f"{task}/{split}_reference") < position


@pytest.mark.parametrize("job", swept_jobs())
def test_every_job_composes_validates_and_is_what_its_name_says(job: str, compose_job) -> None:
    cfg = compose_job(job)
    choices = cfg.hydra.runtime.choices
    task, name = job.split("/")
    split, rest = name.split("_", 1)
    assert choices.task == task and split_of(cfg) == split
    assert cfg.eval.episodes == PAPER_EPISODES[task][split]
    assert cfg.eval.reference_from is None  # set when the job runs (sibling_reference)
    if rest == "reference":
        assert choices.controller == "oracle"
    else:
        level = next((level for level in LEVELS if rest.endswith(f"_{level}")), None)
        controller = rest[: -len(level) - 1] if level else rest
        assert choices.controller == controller
        if level:
            assert (choices.perception, choices.navigation) == LEVELS[level]
    assert cfg.hydra.sweep.dir == "outputs/paper"
    del cfg.hydra
    validate_config(cfg)


def test_the_quick_option_runs_three_episodes_a_job_in_its_own_directory(compose_job) -> None:
    cfg = compose_job("vsp/seen_hiprl_gt_det", "paper_quick")
    params = cfg.hydra.sweeper.params
    # A sweep parameter, so that it wins over the jobs' own counts, and a command line's wins over it.
    assert str(params["eval.episodes"]) == "3" and cfg.hydra.sweep.dir == "outputs/paper_quick"
    assert [job.strip() for job in params["+experiment/paper_jobs"].split(",")] == swept_jobs()
    assert cfg.hydra.runtime.choices.task == "vsp" and split_of(cfg) == "seen"


def test_a_job_reuses_its_test_sets_reference_job(tmp_path: Path, compose_job) -> None:
    cfg = compose_job("iqa/seen_hiprl_learned")
    choices = cfg.hydra.runtime.choices
    assert sibling_reference(choices, tmp_path, cfg) == tmp_path / "iqa" / "seen_reference"
    reference = compose_job("iqa/seen_reference")
    assert sibling_reference(reference.hydra.runtime.choices, tmp_path, reference) is None


def test_command_line_checks_accept_the_sweep_and_refuse_an_unknown_job() -> None:
    check_command_line(["-m", "+experiment=paper"])
    check_command_line(["-m", "+experiment=paper_quick", "+experiment/paper_jobs=iqa/unseen_reference,vsp/seen_reference"])
    with pytest.raises(HiprlError, match="no_such_job"):
        check_command_line(["-m", "+experiment=paper", "+experiment/paper_jobs=iqa/no_such_job"])


def test_a_job_is_complete_only_with_its_own_fingerprint(tmp_path: Path) -> None:
    assert not job_is_complete(tmp_path, "abc")
    (tmp_path / DONE_FILE).write_text(json.dumps({"config_sha256": "abc", "mode": "eval"}))
    assert not job_is_complete(tmp_path, "abc")  # an evaluation also needs its metrics.json
    (tmp_path / "metrics.json").write_text("{}")
    assert job_is_complete(tmp_path, "abc") and not job_is_complete(tmp_path, "abd")


def hiprl(*args: str, timeout: int = 600) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "hiprl", *args], capture_output=True, text=True, timeout=timeout,
                          check=False)


def test_overriding_what_the_jobs_are_or_running_one_job_is_refused_before_any_starts(tmp_path: Path) -> None:
    result = hiprl("-m", "+experiment=paper", "task=iqa", f"hydra.sweep.dir={tmp_path}")
    assert result.returncode == 2
    assert result.stderr.strip().splitlines()[-1].startswith("hiprl: error: task=iqa: each job of the paper sweep")
    single = hiprl("+experiment=paper_quick", f"hydra.run.dir={tmp_path / 'single'}")
    assert single.returncode == 2 and "is a sweep: run it with -m" in single.stderr
    assert not list(tmp_path.rglob("metrics.json"))


# The cheapest sweep: random controllers, one IQA episode, tiny frames.
CHEAP = ["task=iqa", "eval.episodes=1", "controller@eval.reference=random", "controller@eval.baseline=random",
         "simulator.width=32", "simulator.height=32", "eval.progress=false",
         "+hydra.callbacks.summary._target_=hiprl.runner.sweep.SweepSummary"]


def test_a_failed_job_is_recorded_the_others_run_and_a_rerun_skips_what_is_complete(tmp_path: Path) -> None:
    # Reference results of other episodes: the config is valid, the job fails once it starts.
    elsewhere = tmp_path / "elsewhere.jsonl"
    elsewhere.write_text(json.dumps({"scene": "FloorPlan99", "seed": 0, "question": "Is there a mug?",
                                     "shortest_path_length": 1, "reference_success": True,
                                     "baseline_success": False}) + "\n")
    sweep = tmp_path / "sweep"
    args = ["-m", f"eval.reference_from=null,{elsewhere},null", "seed=0,1", "controller=random", *CHEAP,
            f"hydra.sweep.dir={sweep}", "hydra.sweep.subdir=${hydra.job.num}"]
    first = hiprl(*args)
    assert first.returncode == 1, first.stderr  # some job failed
    jobs = sorted(sweep.iterdir(), key=lambda p: p.name)
    failed = [job for job in jobs if (job / "failed.json").is_file()]
    done = [job for job in jobs if (job / DONE_FILE).is_file()]
    assert [job.name for job in failed] == ["2", "3"]  # the foreign reference, at both seeds
    assert [job.name for job in done] == ["0", "1", "4", "5"] and all((job / "metrics.json").is_file() for job in done)
    record = json.loads((failed[0] / "failed.json").read_text())
    assert "are not in elsewhere.jsonl" in record["error"] and "\n" not in record["error"]
    assert record["controller"] == "random"
    assert "2 failed" in first.stderr and "4 complete" in first.stderr
    second = hiprl(*args)
    assert second.returncode == 1
    assert second.stderr.count("skipped, already complete") == 4
    assert "4 skipped" in second.stderr and "2 failed" in second.stderr
    changed = hiprl(*args[:-2], "eval.episodes=2", f"hydra.sweep.dir={sweep}", "hydra.sweep.subdir=${hydra.job.num}")
    assert "skipped" not in changed.stderr  # another config: the jobs run again


@pytest.mark.slow
def test_the_quick_paper_sweep_and_its_report(tmp_path: Path) -> None:
    """`python -m hiprl -m +experiment=paper_quick`, then `python -m hiprl.runner.report`: every
    configuration of the paper runs (here 1 episode a job, the quick option's 3 overridden, to
    keep CI to minutes: the learned-perception jobs take 40 to 90 s an episode); a job fails only
    where a Learning Only checkpoint is not shipped."""
    sweep = tmp_path / "paper_quick"
    args = ["-m", "+experiment=paper_quick", "eval.episodes=1", "eval.progress=false", f"hydra.sweep.dir={sweep}"]
    result = hiprl(*args, timeout=3600)
    failed = sorted(str(path.parent.relative_to(sweep)) for path in sweep.rglob("failed.json"))
    learning_only = sorted(f"{task}/unseen_learning_only" for task in ("iqa", "vsp")
                           if not (Path("hiprl/learning/checkpoints") / f"learning_only_{task}.pt").is_file())
    assert failed == learning_only, result.stderr[-3000:]
    assert result.returncode == (1 if failed else 0)
    assert len(list(sweep.rglob(DONE_FILE))) == JOBS - len(failed)
    report = subprocess.run([sys.executable, "-m", "hiprl.runner.report", str(sweep)], capture_output=True,
                            text=True, timeout=600, check=False)
    assert report.returncode == 0, report.stderr
    text = (sweep / "report.md").read_text()
    assert "| HIP-RL with GT Detections | 1 |" in text and "| Planner Only | 1 |" in text
    for figure in ("bar_chart.png", "iqa_question_types.png"):
        assert (sweep / "figures" / figure).is_file()
    rerun = hiprl(*args, timeout=600)
    assert rerun.stderr.count("skipped, already complete") == JOBS - len(failed)
