"""Markdown tables for results/learning/README.md: every agent's evaluation on the same unseen
episodes next to Planner Only's, and the training runs' learning curves.

    python results/learning/summarize.py

Evaluations are runner output directories (`metrics.json`, `episodes.jsonl`):
Planner Only's are results/table1/<task>_mapped, the others results/learning/eval/<task>/<agent>.
Learning curves are results/learning/curves/<run>.jsonl.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent
TABLE1 = HERE.parent / "table1"
AGENTS = {  # directory name -> what the table calls it
    "planner_only": "Planner Only",
    "scripted": "Scripted hierarchy (no learning)",
    "hiprl_scratch": "HIP-RL, A3C from scratch",
    "hiprl_clone": "HIP-RL, imitation warm start alone (0 A3C steps)",
    "hiprl_warm": "HIP-RL, imitation warm start + A3C",
}


def _rows(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def _run_dir(task: str, agent: str) -> Path:
    return TABLE1 / f"{task}_mapped" if agent == "planner_only" else HERE / "eval" / task / agent


def comparison_table(task: str) -> str:
    score = "accuracy" if task == "iqa" else "success"
    text = "question" if task == "iqa" else "task"

    def key(e: dict) -> tuple:
        return e["scene"], e["seed"], e[text]

    baseline = {key(e): e["success"] for e in _rows(_run_dir(task, "planner_only") / "episodes.jsonl")}
    header = (f"| {task.upper()} agent | episodes | {score} (± 95% CI) | length | SPL | SSPL | "
              "wins / losses vs Planner Only |")
    lines = [header, "|---|---|---|---|---|---|---|"]
    for agent, name in AGENTS.items():
        run = _run_dir(task, agent)
        if not (run / "metrics.json").is_file():
            continue
        metrics = json.loads((run / "metrics.json").read_text())
        episodes = _rows(run / "episodes.jsonl")
        p, n = metrics[score], metrics["episodes"]
        half = 1.96 * math.sqrt(p * (1 - p) / n)
        paired = [(e["success"], baseline[key(e)]) for e in episodes if key(e) in baseline]
        wins = sum(mine and not theirs for mine, theirs in paired)
        losses = sum(theirs and not mine for mine, theirs in paired)
        versus = "-" if agent == "planner_only" else f"{wins} / {losses}"
        lines.append(f"| {name} | {n} | {100 * p:.1f}% ± {100 * half:.1f} | {metrics['episode_length']:.1f} | "
                     f"{metrics['spl']:.3f} | {metrics['sspl']:.3f} | {versus} |")
    return "\n".join(lines)


def curve_table(run: str, every: int = 1) -> str:
    path = HERE / "curves" / f"{run}.jsonl"
    if not path.is_file():
        return f"(no {path.name})"
    rows = _rows(path)
    lines = [f"| {run}: hierarchical steps | environment steps | episodes | wall s | return | success | entropy |",
             "|---|---|---|---|---|---|---|"]
    for row in rows[every - 1::every]:
        lines.append(f"| {row['hierarchical_steps']} | {row['environment_steps']} | {row['episodes']} | "
                     f"{row['wall_seconds']:.0f} | {row['return']:.2f} | {row['success']:.2f} | {row['entropy']:.2f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    for task in ("vsp", "iqa"):
        print(comparison_table(task), end="\n\n")
    for path in sorted((HERE / "curves").glob("*.jsonl")):
        print(curve_table(path.stem, every=max(1, len(_rows(path)) // 12)), end="\n\n")
