"""Hierarchical step time in A3C training, and where it goes.

    python benchmarks/learning/step_time.py --steps 2000 --out benchmarks/learning/step_time.json

Trains HIP-RL's Meta-Controller from scratch with the committed settings
(`conf/learning/hiprl.yaml`: the paper's A3C alone), one worker in this
process, GT perception, the mapped Navigator and the default Fast Downward
planner, for each task, and times every part of every hierarchical step:
simulator steps, rendering, detection, mapping (fusion included), distance
tables, navigation and exploration planning, planning-state building, planner
calls, episode resets, and the learner (the network's forward and backward
passes and the optimiser: the rest of the training loop's time).

Two costs are paid once per training run, not per step: building each
training room's simulator the first time an episode uses it (training keeps
all of them built) and drawing the training episode pool. They are reported
apart; the mean step time is given without and with them.
"""

from __future__ import annotations

import argparse
import functools
import json
import platform
import tempfile
import time
from collections import defaultdict

import torch

from hiprl.learning.a3c import train
from hiprl.learning.hierarchical_env import HierarchicalEnv
from hiprl.learning.kitchen_env import KitchenFactory
from hiprl.learning.training import TrainingSettings, _training_episodes
from hiprl.learning.vocabulary import default_vocabulary
from hiprl.runner.app import compose_app_config
from hiprl.runner.build import build
from hiprl.runner.modes import simulator_factory

ONCE_PER_RUN = ("trainer start-up", "room simulators built", "episode pool drawn")


class Clock:
    """Seconds by activity, shared by the timed pieces of one run."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.first_reset: float | None = None  # when the first episode began

    def timed(self, activity: str, call, *args):
        started = time.perf_counter()
        try:
            return call(*args)
        finally:
            self.seconds[activity] += time.perf_counter() - started


class TimedHierarchicalEnv(HierarchicalEnv):
    """HIP-RL's environment, adding each episode's activity seconds (the actor's own timers)
    to the clock, and telling first-time room builds from episode resets."""

    def __init__(self, simulator_for, *, clock: Clock, **kwargs) -> None:
        self.clock = clock
        built: set[str] = set()

        def timed_simulator_for(scene: str):
            if scene in built:
                return simulator_for(scene)
            built.add(scene)
            started = time.perf_counter()
            simulator = simulator_for(scene)
            self.build_seconds += time.perf_counter() - started
            return simulator

        self.build_seconds = 0.0
        super().__init__(timed_simulator_for, **kwargs)

    def harvest(self) -> None:
        if self.run is not None:
            for activity, spent in self.run.actor.seconds.items():
                self.clock.seconds[activity] += spent
            self.run.actor.seconds.clear()

    def reset(self, episode):
        self.harvest()
        started, built_before = time.perf_counter(), self.build_seconds
        if self.clock.first_reset is None:
            self.clock.first_reset = started
        observation = super().reset(episode)
        built = self.build_seconds - built_before
        self.clock.seconds["room simulators built"] += built
        self.clock.seconds["environment"] += time.perf_counter() - started - built
        return observation

    def step(self, action, answer=None):
        started = time.perf_counter()
        result = super().step(action, answer)
        self.clock.seconds["environment"] += time.perf_counter() - started
        return result


def training_parts(task_name: str):
    """The task, simulator, detector, navigation and planner `mode=train task=<task_name>`
    builds from the committed config."""
    cfg = compose_app_config(["mode=train", f"task={task_name}", "controller=hiprl", "perception=gt",
                              "navigation=mapped"])
    simulator = simulator_factory(cfg)
    return build(cfg.task), simulator, build(cfg.perception), build(cfg.navigation), build(cfg.planner)


def run(task_name: str, steps: int, seed: int) -> dict:
    task, make_simulator, detector, navigation, planner = training_parts(task_name)
    settings = TrainingSettings.load("hiprl", overrides={
        "a3c": {"total_steps": steps, "workers": 1, "progress": False, "checkpoint_every": 10 * steps,
                "seed": seed}})
    clock = Clock()
    factory = KitchenFactory(
        make_env_around=functools.partial(TimedHierarchicalEnv, clock=clock, detector=detector,
                                          navigation=navigation, planner=planner, config=settings.environment),
        make_simulator=make_simulator,
        episodes=lambda count, pool_seed: clock.timed("episode pool drawn", _training_episodes, task, count,
                                                      pool_seed),
        workers=1, episode_count=settings.episodes, seed=settings.a3c.seed,
    )
    with tempfile.TemporaryDirectory(prefix="hiprl-step-time-") as run_dir:
        started = time.perf_counter()
        result = train(settings.network_config(task.name), default_vocabulary(), settings.a3c, factory, run_dir,
                       task=task.name)
        wall = time.perf_counter() - started
    # Building the shared network and optimiser, before the first episode (its pool drawn apart).
    clock.seconds["trainer start-up"] = clock.first_reset - started - clock.seconds["episode pool drawn"]
    planner.close()
    seconds = dict(clock.seconds)
    environment = seconds.pop("environment")
    once = sum(seconds.get(name, 0.0) for name in ONCE_PER_RUN)
    activities = {name: spent for name, spent in seconds.items() if name not in ONCE_PER_RUN}
    # The environment's time not inside an activity timer: features, the object map, answerer,
    # episode bookkeeping.
    activities["environment (other)"] = environment - sum(activities.values())
    activities["learner (network forward, backward, optimiser)"] = wall - once - environment
    n = result.hierarchical_steps
    return {
        "task": task_name, "hierarchical_steps": n, "environment_steps": result.environment_steps,
        "episodes": result.episodes, "wall_seconds": round(wall, 2),
        "mean_ms_per_step": round(1000 * (wall - once) / n, 1),
        "mean_ms_per_step_with_one_off": round(1000 * wall / n, 1),
        "one_off_seconds": {name: round(seconds.get(name, 0.0), 2) for name in ONCE_PER_RUN},
        "ms_per_step_by_activity": {name: round(1000 * spent / n, 2)
                                    for name, spent in sorted(activities.items(), key=lambda kv: -kv[1])},
    }


def write_markdown(results: dict, path: str) -> None:
    lines = ["# Hierarchical step time in A3C training", "",
             (f"`{results['command']}` on {results['machine']}, torch threads 1, one worker in the trainer's "
              "process, idle machine."), "",
             ("| task | hierarchical steps | environment steps | episodes | ms / step | "
              "ms / step with one-off costs | one-off costs (s) |"),
             "|---|---|---|---|---|---|---|"]
    for r in results["runs"]:
        once = ", ".join(f"{k} {v}" for k, v in r["one_off_seconds"].items())
        lines.append(f"| {r['task']} | {r['hierarchical_steps']} | {r['environment_steps']} | {r['episodes']} | "
                     f"{r['mean_ms_per_step']} | {r['mean_ms_per_step_with_one_off']} | {once} |")
    lines += ["", "Milliseconds per hierarchical step, by activity:", "",
              "| activity | " + " | ".join(r["task"] for r in results["runs"]) + " |",
              "|---|" + "---|" * len(results["runs"])]
    names = list(dict.fromkeys(name for r in results["runs"] for name in r["ms_per_step_by_activity"]))
    for name in names:
        lines.append(f"| {name} | " + " | ".join(str(r["ms_per_step_by_activity"].get(name, 0.0))
                                                  for r in results["runs"]) + " |")
    with open(path, "w") as handle:
        handle.write("\n".join(lines) + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="hierarchical steps per task")
    parser.add_argument("--tasks", nargs="+", default=["iqa", "vsp"])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="benchmarks/learning/step_time.json")
    args = parser.parse_args()
    torch.set_num_threads(1)
    results = {
        "command": f"python benchmarks/learning/step_time.py --steps {args.steps} --seed {args.seed}",
        "machine": f"{platform.processor() or platform.machine()}, {platform.python_version()}",
        "runs": [run(task, args.steps, args.seed) for task in args.tasks],
    }
    with open(args.out, "w") as handle:
        json.dump(results, handle, indent=2)
        handle.write("\n")
    write_markdown(results, args.out.replace(".json", ".md"))
    print(json.dumps(results["runs"], indent=2))


if __name__ == "__main__":
    main()
