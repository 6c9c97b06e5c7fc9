"""Evaluation: run a controller on a split's episodes, score them, write the results.

Each episode is run by the configured controller, by the reference controller
(the planner with global information, whose path length is the episode's l_i
for SPL) and by the baseline controller (Language Only, whose accuracy is
SSPL's b); with `eval.reference_from` the last two come from an earlier
evaluation of the same episodes instead. Episodes are spread over
`eval.workers` processes (or Ray actors, with `eval.backend=ray`, on a local
Ray instance or the cluster at `eval.ray_address`); each builds its components
once and keeps a simulator per room. Episodes are deterministic given their
seed, so every backend and worker count gives the same results.

A run is resumable: each result is appended to `episodes.partial.jsonl` as it
arrives, under a first line naming the run's config (its SHA-256, leaving out
`eval.workers`, `eval.progress`, `eval.backend` and `eval.ray_address`, which
change no episode's result). A run
started in the same output directory with the same config keeps those
results and runs only the missing episodes; any other config starts afresh.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import sys
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import fields, replace
from pathlib import Path
from typing import Any

import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from hiprl.config import Backend
from hiprl.errors import HiprlError
from hiprl.ray_support import ray_actor_cpus, ray_session
from hiprl.runner.build import build, build_agent
from hiprl.runner.references import episode_key, load_reference_rows
from hiprl.sim.interface import Simulator
from hiprl.sim.kept import KeptSimulators
from hiprl.tasks.metrics import EpisodeRecord, summarize

#: eval's keys that change how episodes are run, not their results (left out of run_fingerprint).
RESULT_NEUTRAL = ("workers", "progress", "backend", "ray_address")


class EpisodeWorker:
    """Builds one config's components once; runs and scores episodes with them.

    With `reference_rows` (from `load_reference_rows`) the reference and baseline
    controllers are not built: their results for each episode are looked up. An `agent`
    already built from `cfg.controller` is used instead of building another.
    """

    def __init__(self, cfg: DictConfig, reference_rows: dict[tuple[str, int, str], dict] | None = None,
                 agent: Any = None):
        self.cfg = cfg
        self.task = build(cfg.task)
        self.agent = agent if agent is not None else build_agent(cfg.controller, cfg)
        self.reference_rows = reference_rows
        if reference_rows is None:
            same_as_agent = cfg.eval.reference == cfg.controller
            self.reference = self.agent if same_as_agent else build_agent(cfg.eval.reference, cfg)
            self.baseline = build_agent(cfg.eval.baseline, cfg)
        self.simulator = KeptSimulators(lambda scene: build(cfg.simulator, scene=scene))

    def run(self, episode: Any) -> dict[str, Any]:
        """episodes.jsonl's object for one episode: the task's record, l_i and the baseline's success."""
        started = time.perf_counter()
        simulator = self.simulator(episode.scene)
        outcome = self.agent.run_episode(simulator, self.task, episode)
        record = self.task.score(episode, outcome, simulator.metadata())
        if self.reference_rows is not None:
            known = self.reference_rows[episode_key(episode.scene, episode.seed, getattr(episode, self.task.text_field))]
        else:
            known = self._run_reference_and_baseline(simulator, episode, outcome, record)
        row = replace(record, shortest_path_length=known["shortest_path_length"]).to_dict()
        row[self.task.text_field] = row.pop("text")
        return {
            **row,
            "status": outcome.status,
            "controllers": [entry["controller"] for entry in outcome.trace],  # what ran, in order
            "reference_success": known["reference_success"],
            "baseline_success": known["baseline_success"],
            "seconds": round(time.perf_counter() - started, 3),
        }

    def _run_reference_and_baseline(self, simulator: Simulator, episode: Any, outcome: Any, record: Any) -> dict:
        if self.reference is self.agent:
            reference, reference_record = outcome, record
        else:
            reference = self.reference.run_episode(simulator, self.task, episode)
            reference_record = self.task.score(episode, reference, simulator.metadata())
        baseline = self.baseline.run_episode(simulator, self.task, episode)
        baseline_record = self.task.score(episode, baseline, simulator.metadata())
        return {"shortest_path_length": reference.length, "reference_success": reference_record.success,
                "baseline_success": baseline_record.success}


_worker: EpisodeWorker | None = None


@contextmanager
def one_torch_thread() -> Iterator[None]:
    """Run episodes with torch on one thread, restoring the count after. The workers are the
    parallelism (two workers with a thread per core each made the learned detector's network 10
    times slower on 2 cores), and a fixed count keeps its predictions, which change in the last
    bit with the thread count, the same on any machine."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(threads)


def _init_worker(cfg_yaml: str, reference_rows: dict | None) -> None:
    global _worker
    torch.set_num_threads(1)  # as one_torch_thread, for the whole of a worker process
    _worker = EpisodeWorker(OmegaConf.create(cfg_yaml), reference_rows)


def _run_in_worker(episode: Any) -> dict[str, Any]:
    assert _worker is not None, "worker not initialised"
    return _worker.run(episode)


class _EpisodeActor:
    """A Ray actor around an EpisodeWorker (built on its first episode, so that a failure to
    build is that episode's error, raised in the driver as it would be locally)."""

    def __init__(self, cfg_yaml: str, reference_rows: dict | None) -> None:
        self.args, self.worker = (cfg_yaml, reference_rows), None

    def run(self, position: int, episode: Any) -> tuple[int, dict[str, Any]]:
        if self.worker is None:
            torch.set_num_threads(1)  # as one_torch_thread, for the whole of the actor's process
            self.worker = EpisodeWorker(OmegaConf.create(self.args[0]), self.args[1])
        return position, self.worker.run(episode)


def iter_results(cfg: DictConfig, episodes: list[Any], reference_rows: dict | None = None,
                 agent: Any = None) -> Iterator[tuple[int, dict[str, Any]]]:
    """(episode index, result) as episodes finish, in any order when there are several workers.
    `eval.backend=ray` runs them on `eval.workers` Ray actors; the results are the same. `agent`,
    built from `cfg.controller`, runs the episodes when they run in this process (one worker);
    worker processes build their own."""
    if Backend(cfg.eval.backend) is Backend.ray:
        yield from _ray_results(cfg, episodes, reference_rows)
        return
    if cfg.eval.workers == 1:
        with one_torch_thread():
            worker = EpisodeWorker(cfg, reference_rows, agent)
            for index, episode in enumerate(episodes):
                yield index, worker.run(episode)
        return
    cfg_yaml = OmegaConf.to_yaml(cfg, resolve=True)
    context = multiprocessing.get_context("spawn")  # no forked MuJoCo/EGL state
    with ProcessPoolExecutor(cfg.eval.workers, mp_context=context, initializer=_init_worker,
                             initargs=(cfg_yaml, reference_rows)) as pool:
        futures = {pool.submit(_run_in_worker, episode): i for i, episode in enumerate(episodes)}
        for future in as_completed(futures):
            yield futures[future], future.result()


def _ray_results(cfg: DictConfig, episodes: list[Any],
                 reference_rows: dict | None) -> Iterator[tuple[int, dict[str, Any]]]:
    """iter_results on Ray: each of `eval.workers` actors (a CPU each) builds the components
    once and runs one episode at a time, the next as soon as it is free."""
    if not episodes:
        return
    with ray_session(cfg.eval.ray_address, "eval.backend=ray") as ray:
        from ray.util import ActorPool

        count = min(cfg.eval.workers, len(episodes))
        actor_class = ray.remote(num_cpus=ray_actor_cpus(ray, count))(_EpisodeActor)
        cfg_yaml, rows = OmegaConf.to_yaml(cfg, resolve=True), ray.put(reference_rows)
        actors = [actor_class.remote(cfg_yaml, rows) for _ in range(count)]
        try:
            pool = ActorPool(actors)
            yield from pool.map_unordered(lambda actor, item: actor.run.remote(*item), list(enumerate(episodes)))
        except ray.exceptions.RayTaskError as error:
            if isinstance(error.cause, HiprlError):  # a one-line error, as the local backend gives it
                raise error.cause from None
            raise
        finally:
            for actor in actors:
                ray.kill(actor)


def run_fingerprint(cfg: DictConfig) -> str:
    """SHA-256 of the resolved config, without the keys that change no episode's result."""
    container = OmegaConf.to_container(cfg, resolve=True)
    container["eval"] = {k: v for k, v in container["eval"].items() if k not in RESULT_NEUTRAL}
    return hashlib.sha256(json.dumps(container, sort_keys=True, default=str).encode()).hexdigest()


def resumed_results(partial: Path, fingerprint: str, episodes: list[Any]) -> dict[int, dict[str, Any]]:
    """The results an interrupted run of the same config left in `partial`, by episode index
    (none when the file is missing or from another config; a line cut short is dropped)."""
    if not partial.is_file():
        return {}
    lines = partial.read_text().splitlines()
    try:
        header = json.loads(lines[0]) if lines else {}
    except json.JSONDecodeError:
        return {}
    if not isinstance(header, dict) or header.get("config_sha256") != fingerprint:
        return {}
    results = {}
    for line in lines[1:]:
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        index = row.pop("index", None)
        if (isinstance(index, int) and 0 <= index < len(episodes) and row.get("scene") == episodes[index].scene
                and row.get("seed") == episodes[index].seed):
            results[index] = row
    return results


def run_episodes(cfg: DictConfig, episodes: list[Any], partial: Path, reference_rows: dict | None = None,
                 identity: dict[str, Any] | None = None, agent: Any = None) -> tuple[list[dict[str, Any]], int]:
    """Results of every episode, in episode order, with a progress bar, and how many of them
    an earlier, interrupted run of the same config had left in `partial`. Each new result is
    appended to `partial` as it arrives, so a long run shows (and keeps) its progress; its
    first line names the config's fingerprint and, as `run`, `identity` (what the run is: task,
    controller, ..., so that a report can place a committed partial run without its .hydra/).
    `agent` as for iter_results."""
    fingerprint = run_fingerprint(cfg)
    results = resumed_results(partial, fingerprint, episodes)
    resumed = len(results)
    todo = [i for i in range(len(episodes)) if i not in results]
    progress = None
    with open(partial, "w") as stream:
        stream.write(json.dumps({"config_sha256": fingerprint, **({"run": identity} if identity else {})}) + "\n")
        stream.writelines(json.dumps({"index": i, **results[i]}) + "\n" for i in sorted(results))
        stream.flush()
        for position, result in iter_results(cfg, [episodes[i] for i in todo], reference_rows, agent):
            if progress is None:  # after the first episode: components built, checkpoints loaded
                progress = tqdm(total=len(episodes), initial=resumed, desc="episodes", unit="ep",
                                disable=not cfg.eval.progress, file=sys.stderr)
            index = todo[position]
            results[index] = result
            stream.write(json.dumps({"index": index, **result}) + "\n")
            stream.flush()
            progress.update()
    if progress is not None:
        progress.close()
    return [results[i] for i in range(len(episodes))], resumed


def _number(value: float | None, spec: str) -> str:
    return "n/a" if value is None else format(value, spec)


def format_table(metrics: dict[str, Any]) -> str:
    """The results table printed at the end of a run (undefined values read n/a)."""
    score = "accuracy" if "accuracy" in metrics else "success"
    rows = [
        (score.capitalize(), _number(None if metrics[score] is None else 100 * metrics[score], ".2f") + "%"),
        ("Episode length", _number(metrics["episode_length"], ".1f")),
        ("SPL", _number(metrics["spl"], ".3f")),
        ("SSPL", _number(metrics["sspl"], ".3f")),
        ("Shortest path (mean)", _number(metrics["shortest_path_length"], ".1f")),
        ("Baseline accuracy (b)", _number(metrics["baseline_accuracy"], ".3f")),
        ("Episodes", str(metrics["episodes"])),
        ("Episodes/s", _number(metrics["episodes_per_second"], ".3f")),
    ]
    title = (f"{metrics['task']} | {metrics['controller']} | perception={metrics['perception']} "
             f"navigation={metrics['navigation']} | split={metrics['split']}")
    width = max(len(name) for name, _ in rows)
    return "\n".join([title, "-" * len(title), *(f"{name:<{width}}  {value}" for name, value in rows)])


def evaluate(cfg: DictConfig) -> dict[str, Any]:
    """Evaluate `cfg.controller` on `cfg.split`; writes metrics.json and episodes.jsonl."""

    out_dir = Path(HydraConfig.get().runtime.output_dir)
    choices = HydraConfig.get().runtime.choices
    logger = build(cfg.logger)
    logger.start(out_dir, name=out_dir.name, config=OmegaConf.to_container(cfg, resolve=True))
    # Missing or mismatched weights and checkpoints fail in one line before episodes are drawn
    # (EQA's questions take half a minute to generate). Episodes run in this process reuse this
    # agent; worker processes build their own, so there it is dropped at once (with its planner's
    # translator process).
    agent = build_agent(cfg.controller, cfg)
    if Backend(cfg.eval.backend) is Backend.ray or cfg.eval.workers != 1:
        agent = None
    task = build(cfg.task)
    episodes = list(task.episodes(cfg.split, count=cfg.eval.episodes, seed=cfg.seed))
    reference_from = cfg.eval.reference_from
    reference_rows = load_reference_rows(reference_from, task, episodes) if reference_from is not None else None
    started = time.perf_counter()
    partial = out_dir / "episodes.partial.jsonl"
    identity = {
        "task": choices.get("task"),
        "controller": choices.get("controller"),
        "perception": choices.get("perception"),
        "navigation": choices.get("navigation"),
        "planner": choices.get("planner"),
        "split": str(cfg.split.value if hasattr(cfg.split, "value") else cfg.split),
        "seed": cfg.seed,
    }
    planned = {"episodes": len(episodes), "appearance": OmegaConf.select(cfg, "simulator.appearance")}
    results, resumed = run_episodes(cfg, episodes, partial, reference_rows, {**identity, **planned}, agent)
    seconds = time.perf_counter() - started  # this run's: episodes resumed from an earlier one cost none
    record_keys = {f.name for f in fields(EpisodeRecord)}
    records = [EpisodeRecord(text=result[task.text_field], **{k: v for k, v in result.items() if k in record_keys})
               for result in results]
    baseline_accuracy = sum(result["baseline_success"] for result in results) / len(results)
    with open(out_dir / "episodes.jsonl", "w") as stream:
        stream.writelines(json.dumps(result) + "\n" for result in results)
    partial.unlink()
    metrics = {
        **identity,
        "appearance": planned["appearance"],  # what the report needs of a run, without its .hydra/
        **summarize(records, task=task.name, baseline_accuracy=baseline_accuracy),
        "seconds": round(seconds, 2),
        "episodes_per_second": (len(results) - resumed) / seconds if seconds > 0 else 0.0,
        "resumed_episodes": resumed,
        "reference_from": reference_from,
    }
    (out_dir / "metrics.json").write_text(json.dumps(metrics, indent=2) + "\n")
    logger.summary(metrics)
    logger.finish()
    print(format_table(metrics))
    print(f"results: {out_dir}")
    return metrics
