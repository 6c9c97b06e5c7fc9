"""Markdown tables from compare_<task>.jsonl and the training curves in results/learning/.

    python results/learning/summarize.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _rows(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def comparison_table(task: str) -> str:
    path = HERE / f"compare_{task}.jsonl"
    if not path.is_file():
        return f"(no {path.name})"
    rows = _rows(path)
    agents = list(dict.fromkeys(row["agent"] for row in rows))
    # Only episodes every agent ran, so that the numbers are on the same episodes.
    shared = set.intersection(*({row["episode"] for row in rows if row["agent"] == a} for a in agents))
    score = "Accuracy" if task == "iqa" else "Success"
    lines = [f"| {task.upper()} agent | episodes | {score} (± 95% CI) | Episode length | s / episode |",
             "|---|---|---|---|---|"]
    for agent in agents:
        mine = [row for row in rows if row["agent"] == agent and row["episode"] in shared]
        p = sum(row["success"] for row in mine) / len(mine)
        half = 1.96 * math.sqrt(p * (1 - p) / len(mine))
        length = sum(row["length"] for row in mine) / len(mine)
        seconds = sum(row["seconds"] for row in mine) / len(mine)
        lines.append(f"| {agent} | {len(mine)} | {100 * p:.1f}% ± {100 * half:.1f} | {length:.1f} | {seconds:.1f} |")
    return "\n".join(lines)


def curve_table(task: str) -> str:
    path = HERE / f"learning_curve_{task}.jsonl"
    if not path.is_file():
        return f"(no {path.name})"
    rows = _rows(path)
    lines = [f"| {task.upper()} hierarchical steps | environment steps | episodes | wall s | return | success |",
             "|---|---|---|---|---|---|"]
    for row in rows:
        lines.append(f"| {row['hierarchical_steps']} | {row['environment_steps']} | {row['episodes']} | "
                     f"{row['wall_seconds']:.0f} | {row['return']:.2f} | {row['success']:.2f} |")
    return "\n".join(lines)


if __name__ == "__main__":
    for task in ("vsp", "iqa"):
        print(comparison_table(task), end="\n\n")
        print(curve_table(task), end="\n\n")
