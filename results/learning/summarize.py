"""Markdown tables for results/learning/README.md: every agent's evaluation on the same unseen
episodes next to Planner Only's, and the training runs' learning curves; and the curves' figures.

    python results/learning/summarize.py

Evaluations are runner output directories (`metrics.json`, `episodes.jsonl`),
results/learning/eval/<task>/<agent>, all on the same 200 unseen episodes with Planner Only's
oracle and Language Only results (eval.reference_from).
Learning curves are results/learning/curves/<run>.jsonl (and .csv). The figures,
figures/<task>_learning_curve.png, draw the long from-scratch runs against the levels of
Planner Only, the scripted hierarchy and Language Only on 200 training episodes
(levels/<task>/<agent>, the distribution the curves are measured on).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent
#: task -> the runs its learning-curve figure draws
FIGURE_RUNS = {"iqa": ("iqa_scratch_120k",), "vsp": ("vsp_scratch_120k",)}
SMOOTH_ROWS = 10  # 200 training episodes per point of the smoothed curve
AGENTS = {  # directory name -> what the table calls it
    "planner_only": "Planner Only",
    "scripted": "Scripted hierarchy (no learning)",
    "hiprl_scratch_120k": "HIP-RL, A3C from scratch (120k steps)",
    "hiprl_warm": "HIP-RL, imitation warm start + A3C",
}


def _rows(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def _run_dir(task: str, agent: str) -> Path:
    return HERE / "eval" / task / agent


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


def training_levels(task: str) -> dict[str, float]:
    """Planner Only's, the scripted hierarchy's and Language Only's score on 200 training episodes."""
    score = "accuracy" if task == "iqa" else "success"
    levels = {}
    for agent, name in (("planner_only", "Planner Only"), ("scripted", "Scripted hierarchy")):
        path = HERE / "levels" / task / agent / "metrics.json"
        if path.is_file():
            metrics = json.loads(path.read_text())
            levels[name] = metrics[score]
            if agent == "planner_only" and task == "iqa":
                levels["Language Only"] = metrics["baseline_accuracy"]
    return levels


def figures() -> list[str]:
    """Write each task's learning-curve figure; say when each curve first reaches each level."""
    from hiprl.runner.figures import Curve, learning_curve_figure

    lines = []
    for task, runs in FIGURE_RUNS.items():
        paths = [HERE / "curves" / f"{run}.csv" for run in runs]
        if not all(path.is_file() for path in paths):
            continue
        curves = [Curve.read(path) for path in paths]
        levels = training_levels(task)
        score = "accuracy" if task == "iqa" else "success"
        out = learning_curve_figure(curves, HERE / "figures" / f"{task}_learning_curve.png", levels, score,
                                    SMOOTH_ROWS, title=f"{task.upper()}: HIP-RL, A3C from scratch (GT detections)")
        for curve in curves:
            for name, value in levels.items():
                step = curve.first_reaching(value, SMOOTH_ROWS)
                lines.append(f"- {curve.name} reaches {name} ({value:.1%}): "
                             + (f"at {step:,} hierarchical steps" if step is not None else "not within "
                                f"{int(curve.steps[-1]):,} steps"))
        lines.append(f"- figure: {out.relative_to(HERE)}")
    return lines


if __name__ == "__main__":
    for task in ("vsp", "iqa"):
        print(comparison_table(task), end="\n\n")
    print("\n".join(figures()), end="\n\n")
    for path in sorted((HERE / "curves").glob("*.jsonl")):
        print(curve_table(path.stem, every=max(1, len(_rows(path)) // 12)), end="\n\n")
