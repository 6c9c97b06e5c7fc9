"""The run functions of the app's training modes: `mode=train`, `mode=dataset` and
`mode=perception_train` (`mode=eval`'s is `hiprl.runner.evaluate.evaluate`).

Each builds the configured components and hands them, already built, to the
library function that does the work (A3C in `hiprl.learning`, dataset
rendering and network training in `hiprl.perception`), then writes its
summary into the Hydra output directory. Simulators are handed down as
factories (`scene -> simulator`) that pickle, since training and rendering
build one per room, some in worker processes.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from hiprl.learning.training import TrainingSettings, train_controller
from hiprl.perception.dataset import DatasetSpec, build_dataset
from hiprl.perception.learned import shipped_weights
from hiprl.perception.training import dataset_splits, load_training_config, train_perception
from hiprl.runner.build import build, build_simulator


def simulator_factory(cfg: DictConfig) -> functools.partial:
    """`scene -> simulator` for the configured simulator, picklable for worker processes."""
    return functools.partial(build_simulator, OmegaConf.to_container(cfg.simulator, resolve=True))


def train_mode(cfg: DictConfig, settings: str | None = None, resume: str | None = None,
               init_from: str | None = None, a3c: dict | None = None, network: dict | None = None,
               environment: dict | None = None, imitation: dict | None = None) -> dict:
    """`mode=train`: trains the configured controller and writes its checkpoint and learning
    curves into the Hydra output directory."""
    runtime = HydraConfig.get().runtime
    run_dir = Path(runtime.output_dir)
    kind = runtime.choices.get("controller")
    sections = (("a3c", a3c), ("network", network), ("environment", environment), ("imitation", imitation))
    overrides = {k: v for k, v in sections if v}
    loaded = TrainingSettings.load(kind, settings, OmegaConf.to_container(OmegaConf.create(overrides)))
    logger = build(cfg.logger)
    logger.start(run_dir, name=run_dir.name, config=OmegaConf.to_container(cfg, resolve=True))
    task = build(cfg.task)
    try:
        result = train_controller(
            loaded, task, simulator_factory(cfg),
            build(cfg.perception), build(cfg.navigation), build(cfg.planner), run_dir, logger, resume,
            init_from,
        )
        summary = {"kind": kind, "task": task.name,
                   "hierarchical_steps": result.hierarchical_steps, "environment_steps": result.environment_steps,
                   "episodes": result.episodes, "updates": result.updates,
                   "wall_seconds": round(result.wall_seconds, 1), "checkpoint": str(result.checkpoint)}
        (run_dir / "training.json").write_text(json.dumps(summary, indent=2) + "\n")
        logger.summary(summary)
    finally:
        logger.finish()
    print(f"trained {kind} for {result.hierarchical_steps} steps ({result.episodes} episodes, "
          f"{result.wall_seconds:.0f} s): {result.checkpoint}")
    return summary


def dataset_mode(cfg: DictConfig, *, out: str, frames_per_room: int | None, val_frames_per_room: int | None,
                 test_frames_per_room: int | None, shard_size: int, looks_per_room: int | None,
                 train_rooms: int | None, rooms: list[str] | None, progress: bool, hires_rgb: bool = False) -> dict:
    """`mode=dataset` (options: conf/mode/dataset.yaml): renders the perception dataset of the
    configured simulator's scenes (its resolution and renderer) with the top-level seed; options
    left null take the defaults of the simulator's scene family."""
    spec = DatasetSpec.with_defaults(
        OmegaConf.to_container(cfg.simulator, resolve=True), cfg.seed,
        frames_per_room=frames_per_room, val_frames_per_room=val_frames_per_room,
        test_frames_per_room=test_frames_per_room, shard_size=shard_size,
        rooms=None if rooms is None else tuple(rooms), looks_per_room=looks_per_room, train_rooms=train_rooms,
        hires_rgb=hires_rgb,
    )
    summary = build_dataset(out, spec, simulator_factory(cfg), progress=progress)
    speed = f", {summary['frames_per_second']} frames/s" if summary["rendered"] else ""
    print(f"dataset {summary['out']}: {', '.join(f'{n} {s}' for s, n in summary['frames'].items())} frames "
          f"({summary['rendered']} rendered, {summary['kept']} kept{speed})")
    return summary


def perception_train_mode(cfg: DictConfig, dataset: str, settings: str = "default",
                          training: dict | None = None) -> dict:
    """`mode=perception_train`: trains the perception network on `dataset` (frames of the
    simulator's size, which the weights are then for, times the network's `output_scale`; its
    classes, those of the dataset's manifest) into the Hydra output directory, resuming there
    when it holds a checkpoint."""
    config = load_training_config(settings, OmegaConf.to_container(OmegaConf.create(training or {})))
    scale = config.network.output_scale
    train_frames, val_frames = dataset_splits(dataset, [cfg.simulator.height * scale, cfg.simulator.width * scale])
    classes = train_frames.manifest.classes
    config.for_classes(classes)  # a dataset of other classes than the settings' fails before the logger starts
    hydra_config = HydraConfig.get()
    run_dir = Path(hydra_config.runtime.output_dir)
    command = " ".join(["python -m hiprl", *hydra_config.overrides.task])
    logger = build(cfg.logger)
    logger.start(run_dir, name=run_dir.name, config={"training": config.to_dict(), "dataset": str(dataset)})
    try:
        result = train_perception(config, train_frames, val_frames, run_dir, logger, command, classes)
        summary = {"weights": str(result.weights), "steps": result.steps, "command": command, **result.metrics}
        (run_dir / "perception_training.json").write_text(json.dumps(summary, indent=2) + "\n")
        logger.summary(summary)
    finally:
        logger.finish()
    print(f"trained perception for {result.steps} steps: {result.weights} (perception=learned on "
          f"{result.vocabulary.name.upper()}'s scenes loads {shipped_weights(result.vocabulary)}, "
          f"or perception.checkpoint={result.weights})")
    return summary
