"""Episode wall time of the non-learned agents, and where it goes.

    python benchmarks/controllers/episode_time.py --episodes 20 --planner default --out benchmarks/controllers/episode_time_default.json
    python benchmarks/controllers/episode_time.py --episodes 20 --planner greedy --out benchmarks/controllers/episode_time_greedy.json

Runs Planner Only (navigation gt and mapped) and the oracle on the first
unseen-room episodes of each task with GT perception, on one core, and
reports per configuration: mean length, mean and p95 seconds per episode,
planner calls and their latency (median and p95 ms a call, as the Planner
controller sees it), and the seconds spent by activity (simulator steps, rendering
for the detector, detection, mapping, distance tables, planning-state
building, planner calls, navigation planning).
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from collections import defaultdict

import numpy as np

from hiprl.controllers import NavigationConfig, OracleAgent, PlannerOnlyAgent
from hiprl.planning import FastDownwardPlanner
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.tasks.task import IQATask, VSPTask


class TimedPlanner(FastDownwardPlanner):
    """The planner as configured, recording each call's wall time."""

    def __init__(self, **options):
        super().__init__(**options)
        self.call_seconds: list[float] = []

    def solve(self, domain_text, problem_text, timeout=None):
        result = super().solve(domain_text, problem_text, timeout)
        self.call_seconds.append(result.seconds)
        return result


PLANNERS = {
    # conf/planner/fast_downward.yaml: lama-first to its first plan, then the route improver
    "default": lambda: TimedPlanner(),
    # greedy search to the first plan, not improved
    "greedy": lambda: TimedPlanner(search="lazy_greedy([ff()], preferred=[ff()])", improve_checks=0),
}
CONFIGURATIONS = {
    "planner_only/gt": lambda planner: PlannerOnlyAgent(planner=planner, navigation=NavigationConfig(mode="gt")),
    "planner_only/mapped": lambda planner: PlannerOnlyAgent(planner=planner,
                                                            navigation=NavigationConfig(mode="mapped")),
    "oracle": lambda planner: OracleAgent(planner=planner),
}


def run(episodes_per_task: int, size: int, planner: str) -> dict:
    simulators: dict[str, KitchenSimulator] = {}
    results = {}
    for task in (IQATask(), VSPTask()):
        episodes = task.episodes("unseen", count=episodes_per_task, seed=0)
        for name, make in CONFIGURATIONS.items():
            timed = PLANNERS[planner]()
            agent = make(timed)
            seconds, lengths, plans, successes = [], [], [], []
            by_activity: dict[str, float] = defaultdict(float)
            for episode in episodes:
                if episode.scene not in simulators:
                    simulators[episode.scene] = KitchenSimulator(episode.scene, width=size, height=size,
                                                                 modalities=("depth", "segmentation"))
                sim = simulators[episode.scene]
                started = time.perf_counter()
                outcome = agent.run_episode(sim, task, episode)
                seconds.append(time.perf_counter() - started)
                lengths.append(outcome.length)
                plans.append(sum(entry.get("plans", 0) for entry in outcome.trace[-1:]))
                successes.append(task.score(episode, outcome, sim.metadata()).success)
                for activity, spent in outcome.seconds.items():
                    if activity != "total":
                        by_activity[activity] += spent
            total = sum(seconds)
            results[f"{task.name}/{name}"] = {
                "episodes": len(episodes),
                "success": float(np.mean(successes)),
                "mean_length": float(np.mean(lengths)),
                "mean_seconds": float(np.mean(seconds)),
                "p95_seconds": float(np.percentile(seconds, 95)),
                "mean_planner_calls": float(np.mean(plans)),
                "planner_call_ms_median": float(np.median(timed.call_seconds) * 1000),
                "planner_call_ms_p95": float(np.percentile(timed.call_seconds, 95) * 1000),
                "planner_call_ms_max": float(np.max(timed.call_seconds) * 1000),
                "planner_calls": len(timed.call_seconds),
                "share_by_activity": {k: round(v / total, 3) for k, v in sorted(by_activity.items(),
                                                                                 key=lambda kv: -kv[1])},
            }
            print(f"{task.name}/{name}: {json.dumps(results[f'{task.name}/{name}'])}", flush=True)
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=10, help="episodes per task")
    parser.add_argument("--size", type=int, default=64, help="image width and height (the simulator default)")
    parser.add_argument("--planner", choices=sorted(PLANNERS), default="default")
    parser.add_argument("--out", help="write the results here as JSON")
    args = parser.parse_args()
    results = {"machine": platform.processor() or platform.machine(), "image_size": args.size,
               "planner": args.planner, "configurations": run(args.episodes, args.size, args.planner)}
    if args.out:
        with open(args.out, "w") as stream:
            json.dump(results, stream, indent=2)
            stream.write("\n")


if __name__ == "__main__":
    main()
