"""What perception weights do to the agent's plan steps: each executed action's outcome, by kind and class.

    python benchmarks/perception/plan_steps.py --task vsp --episodes 80 \
        --checkpoint shipped outputs/perception/train_8epochs/perception.pt --out benchmarks/perception/plan_steps_vsp

Offline mask AP and depth error do not rank weights for the agent (`results/table1/weights_8epochs/`):
weights better on both lost VSP tasks, at fridges and microwaves whose AP rose. This runs Planner Only
with `perception=learned` on the first unseen episodes, once per checkpoint (`shipped`: the package's
weights), and counts the plan actions the Planner controller executed by kind, the class of the record
they act on (the receptacle an Open, Close or Put names, the one a Pickup takes from, the ones a
GotoLocation walks to) and outcome (`ok`, or the failure the controller recorded: "nothing of it in view
to act on", "no path on the map", ...). Episodes, configs and the agent are the evaluation's
(`python -m hiprl task=<task> controller=planner_only perception=learned`), so the counts are exact
and the same on any machine. Writes `<out>.md` and `<out>.json`.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

from planner_episodes import evaluation_episodes, planner_only

ROWS_SHOWN = 30  # the most frequent (kind, class, outcome) rows in the markdown table


def step_counts(task_name: str, episodes: int, checkpoint: str) -> dict:
    """Outcome counts of the executed plan actions, and the tasks done, over the first episodes."""
    overrides = ["perception=learned"]
    if checkpoint != "shipped":
        overrides.append(f"perception.checkpoint={checkpoint}")
    cfg, task, agent = planner_only(task_name, overrides)
    steps: Counter = Counter()
    done = []
    for index, (episode, simulator) in enumerate(evaluation_episodes(cfg, task, episodes)):
        outcome = agent.run_episode(simulator, task, episode)
        if task.score(episode, outcome, simulator.metadata()).success:
            done.append(index)
        for entry in outcome.trace:
            steps += entry_counts(entry, outcome.knowledge)
    return {"checkpoint": checkpoint, "episodes": episodes, "successes": len(done), "done": done,
            "steps": [[*key, count] for key, count in steps.most_common()]}


def entry_counts(entry: dict, knowledge) -> Counter:
    """One Planner controller run's executed actions by (kind, class, outcome). Its failures
    ("action: reason") come in the order their actions ran; equal action strings have equal
    kinds and classes, so matching each failure to the first unmatched occurrence counts exactly."""
    reasons: dict[str, list[str]] = {}
    for failure in entry.get("failures", []):
        action, reason = failure.split(": ", 1)
        reasons.setdefault(action, []).append(reason)
    counts: Counter = Counter()
    for action, destination in zip(entry.get("actions", []), entry.get("destinations", []), strict=True):
        pending = reasons.get(action)
        counts[(*kind_and_class(action, destination, knowledge), pending.pop(0) if pending else "ok")] += 1
    return counts


def kind_and_class(action: str, destination: list[str], knowledge) -> tuple[str, str]:
    """An executed PDDL action's kind and the class of the receptacle record it names, or of the
    ones a GotoLocation walks to ("" for none; classes joined by "+" where a place has several)."""
    name, *arguments = action.strip("()").split()
    receptacles = destination or [a for a in arguments if a.startswith("rec")][-1:]
    return name, "+".join(sorted({knowledge.receptacle(r).receptacle_class for r in receptacles}))


def markdown(task_name: str, runs: list[dict]) -> str:
    names = [run["checkpoint"] for run in runs]
    counts = [{tuple(row[:3]): row[3] for row in run["steps"]} for run in runs]
    keys = sorted(set().union(*counts), key=lambda k: (-sum(c.get(k, 0) for c in counts), k))
    episodes = runs[0]["episodes"]
    command = f"python benchmarks/perception/plan_steps.py --task {task_name} --episodes {episodes} --checkpoint "
    lines = [f"# Plan steps with learned perception, Planner Only, {task_name.upper()}, first {episodes} unseen episodes",
             "", f"`{command}{' '.join(names)}`", "",
             "| checkpoint | tasks done |", "|---|---|",
             *(f"| {run['checkpoint']} | {run['successes']} of {run['episodes']} |" for run in runs), "",
             "| action | class | outcome | " + " | ".join(names) + " |",
             "|---|---|---|" + "---|" * len(runs)]
    for key in keys[:ROWS_SHOWN]:
        lines.append("| " + " | ".join(key) + " | " + " | ".join(str(c.get(key, 0)) for c in counts) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="vsp", choices=("vsp", "iqa"))
    parser.add_argument("--episodes", type=int, default=80)
    parser.add_argument("--checkpoint", nargs="+", default=["shipped"],
                        help="perception.pt files to compare; 'shipped' for the package's weights")
    parser.add_argument("--out", type=Path, default=None, help="path prefix for the .md and .json")
    args = parser.parse_args()
    runs = [step_counts(args.task, args.episodes, checkpoint) for checkpoint in args.checkpoint]
    text = markdown(args.task, runs)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(json.dumps({"task": args.task, "runs": runs}, indent=1) + "\n")


if __name__ == "__main__":
    main()
