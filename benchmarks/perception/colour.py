"""How well the colour namer names what EQA asks about: accuracy on unseen houses, and its cost.

Every object of every unseen house (house-unseen-0..67) is seen from up to four of its viewing
poses at 64x64 (`house_views`: the views the namer was fitted from, drawn the same way), the
pixels of its GT instance mask made a feature and named. Reported: accuracy per view, per
colour and per object class, the confusions, accuracy by mask size, and per object from the
view that shows the most of it (what the EQA answerer names); the same for the fitting set
(re-rendered as the table's `fitting_set` says); the model against simpler ones fitted to the
same features; and the time of a `colour_feature` and a `name` call.

    python benchmarks/perception/colour.py --markdown benchmarks/perception/colour.md
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections import Counter, defaultdict
from pathlib import Path

import numpy as np

from hiprl.perception.colour import (
    MIN_PIXELS,
    RIDGE,
    SHIPPED_TABLE,
    ColourNamer,
    ColourView,
    accuracy,
    colour_feature,
    split_views,
)
from hiprl.sim.house_layout import COLOURS, UNSEEN_HOUSES

MASK_SIZES = ((10, 50), (50, 200), (200, 1000), (1000, 64 * 64 + 1))  # pixels, at 64x64


def named(namer: ColourNamer, views: list[ColourView]) -> np.ndarray:
    return np.array(namer.names(np.array([v.feature for v in views])))


def per_object_accuracy(namer: ColourNamer, views: list[ColourView]) -> tuple[float, float, int]:
    """Accuracy over objects named from the view with the most pixels (what the EQA answerer
    keeps), and from the sum of all their views' costs; the object count."""
    by_object: dict[tuple[str, str], list[int]] = defaultdict(list)
    for index, view in enumerate(views):
        by_object[(view.scene, view.object_id)].append(index)
    costs = namer.costs(np.array([view.feature for view in views]))
    largest, summed = [], []
    for indices in by_object.values():
        colour = views[indices[0]].colour
        largest.append(namer.colours[costs[max(indices, key=lambda i: views[i].pixels)].argmin()] == colour)
        summed.append(namer.colours[costs[indices].sum(axis=0).argmin()] == colour)
    return float(np.mean(largest)), float(np.mean(summed)), len(by_object)


def alternatives(fitting: list[ColourView], unseen: list[ColourView]) -> dict[str, float]:
    """Unseen accuracy of simpler models fitted to the same features: the colours' means alone
    (nearest centroid, Euclidean), and the means with one covariance shared by every colour."""
    features = np.array([v.feature for v in fitting])
    truth = np.array([v.colour for v in fitting])
    means = np.array([features[truth == c].mean(axis=0) for c in COLOURS])
    residuals = features - means[[COLOURS.index(c) for c in truth]]
    shared = np.cov(residuals, rowvar=False) + RIDGE * np.eye(features.shape[1])
    expected = np.array([v.colour for v in unseen])
    results = {}
    for label, covariance in (("nearest centroid", np.eye(features.shape[1])), ("shared covariance", shared)):
        namer = ColourNamer(COLOURS, means, np.repeat(covariance[None], len(COLOURS), axis=0))
        results[label] = float(np.mean(named(namer, unseen) == expected))
    return results


def feature_cost(sizes: list[int], repeats: int) -> dict[int, float]:
    """Median microseconds of a colour_feature call on random pixels, per mask size."""
    rng = np.random.default_rng(0)
    costs = {}
    for size in sizes:
        pixels = rng.integers(0, 256, (size, 3), dtype=np.uint8)
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            colour_feature(pixels)
            times.append(time.perf_counter() - start)
        costs[size] = statistics.median(times) * 1e6
    return costs


def name_cost(namer: ColourNamer, views: list[ColourView], repeats: int) -> float:
    times = []
    for view in views[:repeats]:
        start = time.perf_counter()
        namer.name(view.feature)
        times.append(time.perf_counter() - start)
    return statistics.median(times) * 1e6


def report(namer: ColourNamer, table: dict, table_path: Path, fitting: list[ColourView],
           unseen: list[ColourView], command: str) -> str:
    unseen_names, fitting_names = named(namer, unseen), named(namer, fitting)
    truth = np.array([v.colour for v in unseen])
    fitting_truth = np.array([v.colour for v in fitting])
    unseen_largest, unseen_summed, unseen_objects = per_object_accuracy(namer, unseen)
    fitting_largest, fitting_summed, fitting_objects = per_object_accuracy(namer, fitting)
    fit_set = table["fitting_set"]
    size = fit_set["image_size"]
    setting = (f"Namer `{table_path.name}`, made by `{table['made_by']}`. Views: each object of a house from up "
               f"to {fit_set['views_per_object']} of its viewing poses (seed {fit_set['seed']}), {size}x{size} "
               f"RGB, GT instance masks of at least {MIN_PIXELS} pixels.")
    per_view = (f"| accuracy per view | {np.mean(unseen_names == truth):.3f} | "
                f"{np.mean(fitting_names == fitting_truth):.3f} | >= 0.90 |")
    per_object = (f"| accuracy per object, from its largest view | {unseen_largest:.3f} | {fitting_largest:.3f} | |\n"
                  f"| accuracy per object, from the sum of its views' costs | {unseen_summed:.3f} | "
                  f"{fitting_summed:.3f} | |")
    lines = [f"```bash\n{command}\n```", "", setting, "",
             "| | unseen houses | fitting set (training houses) | target (unseen) |", "|---|---|---|---|",
             f"| houses | {len({v.scene for v in unseen})} | {fit_set['houses']} | |",
             f"| objects | {unseen_objects} | {fitting_objects} | |",
             f"| views | {len(unseen)} | {len(fitting)} | |", per_view, per_object, ""]

    lines += ["## Per colour (unseen houses)", "",
              "| colour | views | accuracy | named instead (views) |", "|---|---|---|---|"]
    for colour in COLOURS:
        own = truth == colour
        wrong = Counter(unseen_names[own & (unseen_names != truth)])
        instead = ", ".join(f"{name} {count}" for name, count in wrong.most_common(3)) or "-"
        lines.append(f"| {colour} | {own.sum()} | {np.mean(unseen_names[own] == colour):.3f} | {instead} |")

    lines += ["", "## Confusion (unseen houses; rows: true colour, columns: named)", "",
              "| | " + " | ".join(COLOURS) + " |", "|---" * (len(COLOURS) + 1) + "|"]
    for colour in COLOURS:
        row = Counter(unseen_names[truth == colour])
        lines.append(f"| **{colour}** | " + " | ".join(str(row[name] or "") for name in COLOURS) + " |")

    misses = Counter((v.colour, name, v.object_type) for v, name in zip(unseen, unseen_names) if name != v.colour)
    lines += ["", "## Misses (unseen houses), most first", "",
              "| true colour | named | class | views |", "|---|---|---|---|"]
    lines += [f"| {true} | {name} | {cls} | {count} |" for (true, name, cls), count in misses.most_common(10)]

    by_class: dict[str, list[bool]] = defaultdict(list)
    for view, name in zip(unseen, unseen_names):
        by_class[view.object_type].append(name == view.colour)
    worst = sorted(by_class.items(), key=lambda item: np.mean(item[1]))
    lines += ["", "## Per object class (unseen houses), worst first", "",
              "| class | views | accuracy | errors |", "|---|---|---|---|"]
    lines += [f"| {cls} | {len(hits)} | {np.mean(hits):.3f} | {len(hits) - sum(hits)} |" for cls, hits in worst]

    pixels = np.array([v.pixels for v in unseen])
    lines += ["", "## By mask size (unseen houses)", "", "| mask pixels | views | accuracy |", "|---|---|---|"]
    for low, high in MASK_SIZES:
        inside = (pixels >= low) & (pixels < high)
        if inside.any():
            lines.append(f"| {low}-{high - 1} | {inside.sum()} | {np.mean(unseen_names[inside] == truth[inside]):.3f} |")

    lines += ["", "## Model (unseen houses, the same features)", "", "| model | accuracy per view |", "|---|---|"]
    lines += [f"| {label} | {value:.3f} |" for label, value in alternatives(fitting, unseen).items()]
    lines.append(f"| a Gaussian per colour (shipped) | {np.mean(unseen_names == truth):.3f} |")

    sizes = {MIN_PIXELS: "the fewest named", int(np.median(pixels)): "the unseen views' median mask",
             int(np.percentile(pixels, 90)): "their 90th percentile", 64 * 64: "a whole 64x64 image"}
    costs = feature_cost(list(sizes), repeats=2000)
    lines += ["", "## Cost (one thread)", "", "| call | median |", "|---|---|"]
    lines += [f"| `colour_feature`, {size} pixels ({sizes[size]}) | {cost:.1f} us |" for size, cost in costs.items()]
    lines.append(f"| `ColourNamer.name` | {name_cost(namer, unseen, repeats=2000):.1f} us |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--table", type=Path, default=SHIPPED_TABLE, help="the namer's JSON table")
    parser.add_argument("--unseen-houses", type=int, default=UNSEEN_HOUSES)
    parser.add_argument("--markdown", type=Path, help="write the report here (else print it)")
    args = parser.parse_args()
    table = json.loads(args.table.read_text())
    namer = ColourNamer.from_json(table)
    fit_set = table["fitting_set"]
    unseen = split_views("unseen", args.unseen_houses, fit_set["views_per_object"], fit_set["seed"],
                         fit_set["image_size"])
    fitting = split_views(fit_set["split"], fit_set["houses"], fit_set["views_per_object"], fit_set["seed"],
                          fit_set["image_size"])
    if round(accuracy(namer, fitting), 4) != fit_set["accuracy"] or len(fitting) != fit_set["views"]:
        print("warning: the fitting set renders differently now than when the table was made: refit it")
    command = "python benchmarks/perception/colour.py"
    command += f" --table {args.table}" if args.table != SHIPPED_TABLE else ""
    command += f" --unseen-houses {args.unseen_houses}" if args.unseen_houses != UNSEEN_HOUSES else ""
    command += f" --markdown {args.markdown}" if args.markdown else ""
    text = report(namer, table, args.table, fitting, unseen, command)
    if args.markdown:
        args.markdown.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
