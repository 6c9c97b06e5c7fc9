"""HIP-RL's trained Meta-Controller next to Planner Only and a scripted controller
sequence, on the same unseen-room episodes (GT detections).

The scripted sequence is what the hierarchy offers before any learning:
Scanner, then Planner, then (VSP, while the Planner has not reached the goal)
Explorer, Scanner, Planner again, up to `--rounds` times; then the Stopper
with the rule-based Answerer's reading. It tells apart "the hierarchy cannot
beat Planner Only here" from "the Meta-Controller has not learned it yet".

    python results/learning/compare.py --task vsp --episodes 40 --checkpoint hiprl/learning/checkpoints/hiprl_vsp.pt

Writes results/learning/compare_<task>.jsonl (one line per episode and agent,
appended as it goes; a rerun skips what the file already has) and prints a summary.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from hiprl.controllers import NavigationConfig, PlannerOnlyAgent
from hiprl.learning.agents import HiprlAgent, ScriptedHierarchyAgent
from hiprl.planning import get_planner
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.tasks.task import IQATask, VSPTask

HERE = Path(__file__).resolve().parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", choices=("iqa", "vsp"), required=True)
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--checkpoint", help="HIP-RL's checkpoint (default: the one shipped for the task)")
    parser.add_argument("--out", help="the JSONL to append to (default: results/learning/compare_<task>.jsonl)")
    parser.add_argument("--navigation", choices=("gt", "mapped"), default="mapped")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--agents", default="hiprl,planner_only,scripted", help="comma-separated, from "
                        "hiprl, planner_only, scripted")
    parser.add_argument("--greedy", action="store_true", help="HIP-RL takes its most probable controller")
    args = parser.parse_args()

    task = IQATask() if args.task == "iqa" else VSPTask()
    episodes = task.episodes("unseen", count=args.episodes, seed=0)
    navigation = NavigationConfig(mode=args.navigation)
    planner = get_planner("fast_downward")
    makers = {
        "hiprl": lambda: HiprlAgent(checkpoint=args.checkpoint, task=args.task, navigation=navigation,
                                    planner=planner, greedy=args.greedy),
        "planner_only": lambda: PlannerOnlyAgent(planner=planner, navigation=navigation),
        "scripted": lambda: ScriptedHierarchyAgent(navigation=navigation, planner=planner, rounds=args.rounds),
    }
    agents = {name: makers[name]() for name in args.agents.split(",")}
    simulators: dict[str, KitchenSimulator] = {}
    out = Path(args.out) if args.out else HERE / f"compare_{args.task}.jsonl"
    rows = [json.loads(line) for line in out.read_text().splitlines()] if out.is_file() else []
    done = {(row["agent"], row["episode"]) for row in rows}  # a rerun goes on where the last one stopped
    for number, episode in enumerate(episodes):
        if all((name, number) in done for name in agents):
            continue
        if episode.scene not in simulators:
            simulators[episode.scene] = KitchenSimulator(episode.scene, 128, 128)
        sim = simulators[episode.scene]
        for name, agent in agents.items():
            if (name, number) in done:
                continue
            started = time.perf_counter()
            outcome = agent.run_episode(sim, task, episode)
            record = task.score(episode, outcome, sim.metadata())
            row = {"success": record.success, "length": outcome.length, "status": outcome.status,
                   "controllers": [entry["controller"] for entry in outcome.trace]}
            row.update(agent=name, episode=number, scene=episode.scene, seed=episode.seed,
                       seconds=round(time.perf_counter() - started, 2))
            rows.append(row)
            with open(out, "a") as stream:
                stream.write(json.dumps(row) + "\n")
        print(f"{args.task} episode {number + 1}/{len(episodes)} done", flush=True)
    for name in agents:
        mine = [r for r in rows if r["agent"] == name and r["episode"] < args.episodes]
        print(f"{name:14s} success {np.mean([r['success'] for r in mine]):.3f}  "
              f"length {np.mean([r['length'] for r in mine]):.1f}  episodes {len(mine)}")


if __name__ == "__main__":
    main()
