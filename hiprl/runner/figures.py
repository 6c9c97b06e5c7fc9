"""Figures of training runs (matplotlib, written as PNG).

    python -m hiprl.runner.figures RUN_DIR_OR_CSV... --out curves.png \
        [--level "Planner Only=0.73" ...] [--score accuracy] [--smooth 10]

A learning-curve figure has two panels against hierarchical steps: the
success (VSP) or accuracy (IQA) of the training episodes and their return.
Each curve is drawn raw (faint) and as a trailing mean over `smooth` rows;
baselines' levels are horizontal lines, and the paper's marks (26,000 steps:
HIP-RL matches HIMN's final IQA accuracy; 120,000: it has converged) are
vertical ones.
"""

from __future__ import annotations

import argparse
import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

#: The paper's learning-speed marks, in hierarchical steps.
PAPER_MARKS: dict[int, str] = {26_000: "26k (paper: matches HIMN)", 120_000: "120k (paper: converged)"}
CURVE_FILE = "learning_curve.csv"


@dataclass(frozen=True)
class Curve:
    name: str
    steps: np.ndarray  # hierarchical steps at each row's end
    score: np.ndarray  # success or accuracy of the row's training episodes
    returns: np.ndarray

    @classmethod
    def read(cls, path: str | Path, name: str | None = None) -> Curve:
        """A run directory's learning_curve.csv, or such a CSV file."""
        path = Path(path)
        csv_path = path / CURVE_FILE if path.is_dir() else path
        with open(csv_path, newline="") as stream:
            rows = list(csv.DictReader(stream))
        if not rows:
            raise ValueError(f"{csv_path}: no learning-curve rows yet")

        def column(key: str) -> np.ndarray:
            return np.array([float(row[key]) if row[key] not in ("", None) else math.nan for row in rows])

        default = path.name if path.is_dir() else path.stem
        return cls(name or default, column("hierarchical_steps"), column("success"), column("return"))

    def first_reaching(self, level: float, window: int) -> int | None:
        """The first step at which the score's trailing mean reaches `level`, or None."""
        reached = np.nonzero(trailing_mean(self.score, window) >= level)[0]
        return int(self.steps[reached[0]]) if len(reached) else None


def trailing_mean(values: np.ndarray, window: int) -> np.ndarray:
    """The mean of each value and the `window - 1` before it (fewer at the start)."""
    sums = np.cumsum(np.insert(values, 0, 0.0))
    ends = np.arange(1, len(values) + 1)
    counts = np.minimum(ends, max(window, 1))
    return (sums[ends] - sums[ends - counts]) / counts


def learning_curve_figure(curves: Sequence[Curve], out: str | Path, levels: Mapping[str, float] | None = None,
                          score_label: str = "success", smooth: int = 10, title: str = "",
                          marks: Mapping[int, str] = PAPER_MARKS, extend_to_marks: bool = False) -> Path:
    """Write the two-panel figure to `out` (PNG) and return its path. Marks beyond the
    longest curve are left out, unless `extend_to_marks` widens the axes to show them all."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    figure, (score_axis, return_axis) = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    last_step = max(float(curve.steps[-1]) for curve in curves)
    for index, curve in enumerate(curves):
        colour = f"C{index}"
        for axis, values in ((score_axis, curve.score), (return_axis, curve.returns)):
            axis.plot(curve.steps, values, color=colour, alpha=0.2, linewidth=0.8)
            axis.plot(curve.steps, trailing_mean(values, smooth), color=colour, linewidth=1.8, label=curve.name)
    for index, (name, value) in enumerate((levels or {}).items()):
        score_axis.axhline(value, color=f"C{index + len(curves)}", linestyle="--", linewidth=1.2,
                           label=f"{name} ({value:.1%})")
    for step, label in marks.items():
        if extend_to_marks or step <= last_step * 1.05:
            for axis in (score_axis, return_axis):
                axis.axvline(step, color="grey", linestyle=":", linewidth=1.0)
            score_axis.text(step, 0.02, f"{label} ", rotation=90, va="bottom", ha="right", fontsize=8, color="grey",
                            transform=score_axis.get_xaxis_transform())
    score_axis.set(xlabel="hierarchical steps", ylabel=f"training {score_label}", ylim=(0, 1))
    return_axis.set(xlabel="hierarchical steps", ylabel="training return")
    score_axis.legend(loc="upper left", fontsize=8)  # early steps score low: that corner is free
    return_axis.legend(loc="lower right", fontsize=8)
    for axis in (score_axis, return_axis):
        axis.grid(alpha=0.3)
    if title:
        figure.suptitle(title)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=120)
    plt.close(figure)
    return out


def _level(text: str) -> tuple[str, float]:
    name, _, value = text.rpartition("=")
    if not name:
        raise argparse.ArgumentTypeError(f"--level wants NAME=VALUE, got {text!r}")
    return name, float(value)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Learning-curve figure of training runs.")
    parser.add_argument("runs", nargs="+", type=Path, help="run directories or learning_curve.csv files")
    parser.add_argument("--out", type=Path, required=True, help="PNG to write")
    parser.add_argument("--level", type=_level, action="append", default=[], help="a baseline: NAME=VALUE")
    parser.add_argument("--score", default="success", help="what the score axis is called (accuracy for IQA)")
    parser.add_argument("--smooth", type=int, default=10, help="rows in the trailing mean")
    parser.add_argument("--title", default="")
    args = parser.parse_args(argv)
    curves = [Curve.read(path) for path in args.runs]
    levels = dict(args.level)
    out = learning_curve_figure(curves, args.out, levels, args.score, args.smooth, args.title)
    for curve in curves:
        for name, value in levels.items():
            step = curve.first_reaching(value, args.smooth)
            print(f"{curve.name}: reaches {name} ({value:.1%}) "
                  + (f"at {step} steps" if step is not None else "not yet"))
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
