"""What a job of a sweep (`python -m hiprl -m ...`) does beyond a single run.

- **Skip if complete.** A job that finishes writes `done.json` into its output
  directory, with the fingerprint of its config (`run_fingerprint`: the
  resolved config less the eval keys that change no result, `RESULT_NEUTRAL`).
  Run again into the same directory with the same config, the job is skipped with a line saying
  so; an evaluation also needs its metrics.json there. (A sweep directory
  without a timestamp, such as the paper experiment's, makes reruns land in the
  same directories; an interrupted evaluation resumes from its
  episodes.partial.jsonl.)
- **A failure is the job's outcome, not the sweep's end.** Any exception is
  written to `failed.json` (the one-line error, the job's choices, the
  traceback), reported in one line on stderr, and the next job starts.
  `SweepSummary` (a Hydra callback; the paper experiment installs it) ends the
  sweep with one line per failure and exit status 1.
- **A sibling reference.** A job of the paper sweep reuses the results of its
  test set's reference job (`hiprl.runner.paper.sibling_reference`) through
  `eval.reference_from`, set here once that job has left its episodes.jsonl;
  if it has not (it failed, or a parallel launcher has not finished it), the
  job runs its own reference and says so: the same numbers, at the
  reference's cost. The fingerprint is taken before, so both count as the
  same config.
"""

from __future__ import annotations

import json
import sys
import time
import traceback
from pathlib import Path
from typing import Any

from hydra.core.hydra_config import HydraConfig
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from hiprl.errors import HiprlError

DONE_FILE = "done.json"  # a sweep job that finished: its config's fingerprint
FAILED_FILE = "failed.json"  # a sweep job that failed: its one-line error
#: This process's sweep jobs, in order: {"job", "status" (complete, skipped, failed), "message"}.
SWEEP_OUTCOMES: list[dict[str, str]] = []


def in_sweep() -> bool:
    """Whether the running Hydra job is one job of a multirun."""
    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def job_is_complete(job_dir: Path, fingerprint: str) -> bool:
    """Whether `job_dir` holds a finished sweep job of the config with this fingerprint."""
    try:
        record = json.loads((job_dir / DONE_FILE).read_text())
    except (OSError, json.JSONDecodeError):
        return False
    if not isinstance(record, dict) or record.get("config_sha256") != fingerprint:
        return False
    return record.get("mode") != "eval" or (job_dir / "metrics.json").is_file()


def one_line_error(error: BaseException) -> str:
    """A HiprlError's own line; anything else as `Type: first line`."""
    text = str(error).strip()
    first = text.splitlines()[0] if text else ""
    if isinstance(error, HiprlError):
        return first or type(error).__name__
    return f"{type(error).__name__}: {first}" if first else type(error).__name__


def run_sweep_job(cfg: DictConfig) -> Any:
    """Run one sweep job as the module's docstring says; returns the run's result, or None
    when it was skipped or failed."""
    from hiprl.runner.build import build
    from hiprl.runner.evaluate import run_fingerprint
    from hiprl.runner.paper import sibling_reference, split_of
    from hiprl.runner.validate import validate_config

    hydra_cfg = HydraConfig.get()
    job_dir = Path(hydra_cfg.runtime.output_dir)
    sweep_dir = Path(hydra_cfg.sweep.dir)
    try:
        name = str(job_dir.resolve().relative_to(sweep_dir.resolve()))
    except ValueError:
        name = job_dir.name
    started = time.perf_counter()
    fingerprint = None
    try:
        fingerprint = run_fingerprint(cfg)
        if job_is_complete(job_dir, fingerprint):
            print(f"hiprl: {name}: skipped, already complete in {job_dir}", file=sys.stderr)
            SWEEP_OUTCOMES.append({"job": name, "status": "skipped", "message": ""})
            return None
        (job_dir / DONE_FILE).unlink(missing_ok=True)
        reference = sibling_reference(hydra_cfg.runtime.choices, sweep_dir, cfg)
        if reference is not None and (reference / "episodes.jsonl").is_file():
            cfg.eval.reference_from = str(reference)
        elif reference is not None:
            print(f"hiprl: {name}: its reference {reference} is not complete; running its own reference "
                  f"(the planner with global information and Language Only) instead", file=sys.stderr)
        validate_config(cfg)
        result = build(cfg.mode)(cfg)
    except Exception as error:  # noqa: BLE001 (any failure of one job is that job's outcome)
        message = one_line_error(error)
        (job_dir / FAILED_FILE).write_text(json.dumps({
            "job": name, "error": message, "type": type(error).__name__, **_choices(hydra_cfg),
            "split": split_of(cfg), "episodes": OmegaConf.select(cfg, "eval.episodes"),
            "config_sha256": fingerprint, "overrides": list(hydra_cfg.overrides.task),
            "seconds": round(time.perf_counter() - started, 2), "traceback": traceback.format_exc(),
        }, indent=2, default=str) + "\n")
        print(f"hiprl: {name}: failed: {message} ({job_dir / FAILED_FILE})", file=sys.stderr)
        SWEEP_OUTCOMES.append({"job": name, "status": "failed", "message": message})
        return None
    (job_dir / FAILED_FILE).unlink(missing_ok=True)
    (job_dir / DONE_FILE).write_text(json.dumps({
        "job": name, "mode": hydra_cfg.runtime.choices.get("mode"), "config_sha256": fingerprint,
        "seconds": round(time.perf_counter() - started, 2), "overrides": list(hydra_cfg.overrides.task),
    }, indent=2) + "\n")
    SWEEP_OUTCOMES.append({"job": name, "status": "complete", "message": ""})
    return result


def _choices(hydra_cfg: Any) -> dict[str, Any]:
    return {key: hydra_cfg.runtime.choices.get(key)
            for key in ("task", "controller", "perception", "navigation", "planner", "mode")}


def scan_sweep(sweep_dir: Path) -> list[dict[str, str]]:
    """Outcomes read from the job markers under a sweep directory (for jobs that ran in
    other processes, as with the joblib or submitit launchers)."""
    outcomes = []
    for hydra_dir in sorted(sweep_dir.rglob(".hydra")):
        job_dir = hydra_dir.parent
        name = str(job_dir.relative_to(sweep_dir))
        if (job_dir / FAILED_FILE).is_file():
            try:
                message = str(json.loads((job_dir / FAILED_FILE).read_text()).get("error", ""))
            except (OSError, json.JSONDecodeError):
                message = "(unreadable failed.json)"
            outcomes.append({"job": name, "status": "failed", "message": message})
        elif (job_dir / DONE_FILE).is_file():
            outcomes.append({"job": name, "status": "complete", "message": ""})
        else:
            outcomes.append({"job": name, "status": "unfinished", "message": ""})
    return outcomes


class SweepSummary(Callback):
    """Ends a sweep with a line of counts, one line per failed job and the report command;
    exit status 1 when a job failed."""

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        SWEEP_OUTCOMES.clear()

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        outcomes = list(SWEEP_OUTCOMES) or scan_sweep(sweep_dir)
        counts: dict[str, int] = {}
        for outcome in outcomes:
            counts[outcome["status"]] = counts.get(outcome["status"], 0) + 1
        summary = ", ".join(f"{count} {status}" for status, count in sorted(counts.items()))
        print(f"hiprl: sweep of {len(outcomes)} jobs in {sweep_dir}: {summary}", file=sys.stderr)
        failed = [outcome for outcome in outcomes if outcome["status"] == "failed"]
        for outcome in failed:
            print(f"hiprl:   failed {outcome['job']}: {outcome['message']}", file=sys.stderr)
        print(f"hiprl: report: python -m hiprl.runner.report {sweep_dir}", file=sys.stderr)
        if failed:
            sys.exit(1)
