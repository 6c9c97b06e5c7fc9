"""The evaluation's Planner Only agent and episodes, for benchmarks that watch it act (plan_steps.py,
target_seen.py): the configs composed as `python -m hiprl task=<task> controller=planner_only ...`
composes them, and one simulator per scene, kept for its episodes and closed after the last."""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from omegaconf import DictConfig

from hiprl.runner.app import compose_app_config
from hiprl.runner.build import build, build_agent
from hiprl.runner.evaluate import one_torch_thread


def planner_only(task_name: str, overrides: Sequence[str] = ()) -> tuple[DictConfig, object, object]:
    """(config, task, agent) for Planner Only on `task_name`, with further overrides."""
    cfg = compose_app_config([f"task={task_name}", "controller=planner_only", *overrides])
    return cfg, build(cfg.task), build_agent(cfg.controller, cfg)


def evaluation_episodes(cfg: DictConfig, task, count: int) -> Iterator[tuple[object, object]]:
    """(episode, its scene's simulator) for the evaluation's first `count` episodes, with the network
    on one torch thread as the evaluation's workers run it."""
    simulators = {}
    try:
        with one_torch_thread():
            for episode in task.episodes(cfg.split, count=count, seed=cfg.seed):
                if episode.scene not in simulators:
                    simulators[episode.scene] = build(cfg.simulator, scene=episode.scene)
                yield episode, simulators[episode.scene]
    finally:
        for simulator in simulators.values():
            simulator.close()
