"""Where a learned-perception episode's time goes: the evaluation's agents, one core, by activity.

    python benchmarks/controllers/learned_episode_time.py --episodes 30 --out benchmarks/controllers/learned_episode_time

Runs the evaluation's agent (`python -m hiprl task=<task> controller=<controller> perception=learned`,
its configs composed as the app composes them) on the first unseen-room episodes, with the
network on one torch thread as the evaluation's workers run it, and reports per configuration:
success, mean length, seconds per episode (mean, p95), planner calls, how many of them
translated afresh, their latency (median and p95 ms) and the time by activity (the Actor's
timers: simulator steps, rendering, detection, mapping, distance tables, planning state,
planner, navigation planning). Times are wall clock: run it on an otherwise idle machine, or
run two revisions side by side, one a core, to compare them under the same load.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from hiprl.planning.backends.base import Planner
from hiprl.planning.backends.fast_downward import FastDownwardPlanner
from hiprl.runner.app import compose_app_config
from hiprl.runner.build import build, build_agent
from hiprl.runner.evaluate import one_torch_thread

CONFIGURATIONS = (("iqa", "hiprl"), ("iqa", "planner_only"), ("vsp", "hiprl"), ("vsp", "planner_only"))


class CallLog:
    """Every planner call's wall time, and how many calls translated afresh (all planners of the
    process: the agents build their own)."""

    def __init__(self):
        self.seconds: list[float] = []
        self.translations = 0
        solve, translate = Planner.solve, FastDownwardPlanner._translate

        def timed_solve(planner, *args, **kwargs):
            result = solve(planner, *args, **kwargs)
            self.seconds.append(result.seconds)
            return result

        def counted_translate(planner, *args, **kwargs):
            self.translations += 1
            return translate(planner, *args, **kwargs)

        Planner.solve, FastDownwardPlanner._translate = timed_solve, counted_translate

    def reset(self) -> None:
        self.seconds, self.translations = [], 0


def run(task_name: str, controller: str, episodes: int, calls: CallLog) -> dict:
    cfg = compose_app_config([f"task={task_name}", f"controller={controller}", "perception=learned"])
    task, agent = build(cfg.task), build_agent(cfg.controller, cfg)
    simulators, seconds, lengths, successes = {}, [], [], []
    by_activity: dict[str, float] = defaultdict(float)
    calls.reset()
    with one_torch_thread():
        for episode in task.episodes(cfg.split, count=episodes, seed=cfg.seed):
            if episode.scene not in simulators:
                simulators[episode.scene] = build(cfg.simulator, scene=episode.scene)
            simulator = simulators[episode.scene]
            started = time.perf_counter()
            outcome = agent.run_episode(simulator, task, episode)
            seconds.append(time.perf_counter() - started)
            lengths.append(outcome.length)
            successes.append(task.score(episode, outcome, simulator.metadata()).success)
            for activity, spent in outcome.seconds.items():
                if activity != "total":
                    by_activity[activity] += spent
    for simulator in simulators.values():
        simulator.close()
    total = sum(seconds)
    return {
        "episodes": len(seconds),
        "success": float(np.mean(successes)),
        "mean_length": float(np.mean(lengths)),
        "mean_seconds": float(np.mean(seconds)),
        "p95_seconds": float(np.percentile(seconds, 95)),
        "planner_calls": len(calls.seconds),
        "fresh_translations": calls.translations,
        "planner_call_ms_median": float(np.median(calls.seconds) * 1000) if calls.seconds else 0.0,
        "planner_call_ms_p95": float(np.percentile(calls.seconds, 95) * 1000) if calls.seconds else 0.0,
        "share_by_activity": {k: round(v / total, 3) for k, v in sorted(by_activity.items(), key=lambda kv: -kv[1])},
    }


def markdown(results: dict, command: str) -> str:
    lines = [
        "# Where a learned-perception episode's time goes",
        "",
        f"`{command}` (first unseen-room episodes, seed 0, one core; {results['machine']})",
        "",
        ("| task/agent | episodes | success | length | s/episode | p95 s | planner calls | fresh translations | "
         "call ms (median / p95) | top shares of time |"),
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, row in results["configurations"].items():
        shares = ", ".join(f"{k} {v:.0%}" for k, v in list(row["share_by_activity"].items())[:3])
        lines.append(
            f"| {name} | {row['episodes']} | {row['success']:.0%} | {row['mean_length']:.1f} | "
            f"{row['mean_seconds']:.2f} | {row['p95_seconds']:.2f} | {row['planner_calls']} | "
            f"{row['fresh_translations']} | {row['planner_call_ms_median']:.0f} / {row['planner_call_ms_p95']:.0f} | "
            f"{shares} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=30, help="episodes per configuration")
    parser.add_argument("--configurations", nargs="+", default=[f"{t}/{c}" for t, c in CONFIGURATIONS],
                        help="task/controller pairs")
    parser.add_argument("--out", type=Path, default=None, help="path prefix for the .md and .json")
    args = parser.parse_args()
    calls = CallLog()
    configurations = {}
    for name in args.configurations:
        task_name, controller = name.split("/")
        configurations[name] = run(task_name, controller, args.episodes, calls)
        print(name, json.dumps(configurations[name]), flush=True)
    results = {"machine": platform.processor() or platform.machine(), "configurations": configurations}
    command = (f"python benchmarks/controllers/learned_episode_time.py --episodes {args.episodes} "
               f"--configurations {' '.join(args.configurations)}")
    text = markdown(results, command)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
