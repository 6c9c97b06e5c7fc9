"""Where the learned agent loses its tasks: was the object it is after ever in view, and did the detector see it?

    python benchmarks/perception/target_seen.py --task vsp --episodes 80 --out benchmarks/perception/target_seen_vsp

Runs Planner Only with `perception=learned` (the evaluation's configs and episodes, as plan_steps.py does) and,
beside every view the detector is given, renders the simulator's true segmentation of the same view (a free
render: no step, nothing in the episode changes). Per view it notes the pixels of the largest true object of
the task's class and whether a detection of that class
has its image point on one of them. Per episode: the first view that showed the object (with at least
`--min-pixels` of it), the first that detected it, the largest it ever appeared. Each episode falls in one of:

- object never in view: the agent never looked where one is (an exploration failure);
- in view, never detected: the detector missed it in every view that showed it;
- detected, task failed: the agent saw it and still failed (acting, the map, or a wrong belief elsewhere);
- task done.

The rows say how many episodes each holds, and for the "never detected" ones how large the object appeared:
a few pixels at the agent's resolution are below what the network can resolve. Writes `<out>.md` and `<out>.json`.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from dataclasses import replace
from pathlib import Path

import numpy as np
from planner_episodes import evaluation_episodes, planner_only

PERCEPTIONS = ("learned", "learned_masks", "learned_depth", "gt", "gt_without_ids")
CATEGORIES = ("object never in view", "in view, never detected", "detected, task failed", "task done")
PIXEL_BINS = ((1, 4), (4, 10), (10, 25), (25, 100), (100, None))  # [low, high) pixels of the object


class WithoutIds:
    """GT detections with the simulator's ids taken away: fusion merges by geometry, locations
    are chosen on the map and interactions name image points, as with a learned detector, but
    every detection is right. What it loses against GT is what having no ids costs."""

    def __init__(self, detector):
        self.detector = detector

    def __getattr__(self, name):
        return getattr(self.detector, name)

    def detect(self, observation, intrinsics):
        return [replace(d, instance_id=None) for d in self.detector.detect(observation, intrinsics)]


class WatchedDetector:
    """The agent's detector, with the truth of each view it is given noted beside it."""

    def __init__(self, detector):
        self.detector = detector
        self.simulator = None
        self.object_class = ""
        self.classes: dict[str, str] = {}  # the scene's object ids -> their IQUAD classes
        self.views: list[tuple[int, bool]] = []  # (true pixels of the largest object of the class, detected)

    def __getattr__(self, name):  # everything else is the detector's own
        return getattr(self.detector, name)

    def start(self, simulator, object_class: str) -> None:
        self.simulator, self.object_class, self.views, self.classes = simulator, object_class, [], {}

    def detect(self, observation, intrinsics):
        detections = self.detector.detect(observation, intrinsics)
        truth = self.simulator.observe(("segmentation",))
        if not self.classes:  # the episode's objects, once it has started
            self.classes = {o.object_id: o.iquad_type for o in self.simulator.metadata().objects}
        wanted = [i for i, object_id in enumerate(truth.instance_ids)
                  if self.classes.get(object_id) == self.object_class]
        segmentation = truth.segmentation
        pixels = max((int((segmentation == i).sum()) for i in wanted), default=0)
        height, width = segmentation.shape
        hit = any(
            d.object_class == self.object_class and d.point is not None
            and segmentation[min(int(d.point[1] * height), height - 1), min(int(d.point[0] * width), width - 1)] in wanted
            for d in detections
        )
        self.views.append((pixels, hit))
        return detections


def episode_record(views: list[tuple[int, bool]], success: bool, min_pixels: int) -> dict:
    shown = [i for i, (pixels, _) in enumerate(views) if pixels >= min_pixels]
    detected = [i for i, (_, hit) in enumerate(views) if hit]
    if success:
        category = "task done"
    elif detected:
        category = "detected, task failed"
    elif shown:
        category = "in view, never detected"
    else:
        category = "object never in view"
    return {"category": category, "views": len(views), "views_in_view": len(shown),
            "first_in_view": shown[0] if shown else None, "first_detected": detected[0] if detected else None,
            "max_pixels": max((pixels for pixels, _ in views), default=0)}


def watch(task_name: str, episodes: int, min_pixels: int, perception: str) -> list[dict]:
    group = "gt" if perception == "gt_without_ids" else perception
    cfg, task, agent = planner_only(task_name, [f"perception={group}"])
    if perception == "gt_without_ids":
        agent.perception = WithoutIds(agent.perception)
    watched = agent.perception = WatchedDetector(agent.perception)
    records = []
    for episode, simulator in evaluation_episodes(cfg, task, episodes):
        watched.start(simulator, episode.object)
        outcome = agent.run_episode(simulator, task, episode)
        success = bool(task.score(episode, outcome, simulator.metadata()).success)
        records.append({"scene": episode.scene, "seed": episode.seed, "object": episode.object,
                        "status": outcome.status, **episode_record(watched.views, success, min_pixels)})
    return records


def _bin_name(low: int, high: int | None) -> str:
    return f"{low} or more" if high is None else f"{low} to {high - 1}"


def markdown(task_name: str, records: list[dict], min_pixels: int, perception: str) -> str:
    episodes = len(records)
    categories = Counter(r["category"] for r in records)
    title = (f"# Was the object in view, and detected? Planner Only, {perception} perception, "
             f"{task_name.upper()}, first {episodes} unseen episodes")
    command = (f"`python benchmarks/perception/target_seen.py --task {task_name} --episodes {episodes} "
               f"--perception {perception} --min-pixels {min_pixels}`")
    legend = (f"In view: at least {min_pixels} true pixels of an object of the episode's class in a view the "
              "detector was given; detected: a detection of that class with its point on one of them.")
    lines = [title, "", command, "", legend, "", "| episodes | count | share |", "|---|---|---|"]
    lines += [f"| {c} | {categories[c]} | {categories[c] / episodes:.0%} |" for c in CATEGORIES]
    lines += ["", "Largest the object ever appeared, in pixels, by category:", "",
              "| pixels | " + " | ".join(CATEGORIES) + " |", "|---|" + "---|" * len(CATEGORIES)]
    for low, high in PIXEL_BINS:
        row = [sum(1 for r in records if r["category"] == c and low <= r["max_pixels"] and
                   (high is None or r["max_pixels"] < high)) for c in CATEGORIES]
        lines.append(f"| {_bin_name(low, high)} | " + " | ".join(map(str, row)) + " |")
    lines.append("| never any | " + " | ".join(
        str(sum(1 for r in records if r["category"] == c and r["max_pixels"] == 0)) for c in CATEGORIES) + " |")
    by_class: dict[str, Counter] = {}
    for r in records:
        by_class.setdefault(r["object"], Counter())[r["category"]] += 1
    lines += ["", "By the episode's object class:", "",
              "| class | episodes | " + " | ".join(CATEGORIES) + " |", "|---|---|" + "---|" * len(CATEGORIES)]
    for name, counts in sorted(by_class.items(), key=lambda kv: -sum(kv[1].values())):
        lines.append(f"| {name} | {sum(counts.values())} | " + " | ".join(str(counts[c]) for c in CATEGORIES) + " |")
    failed = Counter(r["status"] for r in records if r["category"] == "detected, task failed")
    lines += ["", "How the \"detected, task failed\" episodes ended: " +
              ", ".join(f"{status} {count}" for status, count in failed.most_common()) + "."]
    seen = [r for r in records if r["views_in_view"]]
    if seen:
        share = np.mean([r["views_in_view"] / r["views"] for r in seen])
        lines += ["", (f"Of the {len(seen)} episodes whose object came into view, it was in view in "
                       f"{share:.0%} of their views (mean over episodes).")]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    # VSP only: an IQA question's subject may be absent by design (existence, counting 0)
    parser.add_argument("--task", default="vsp", choices=("vsp",))
    parser.add_argument("--episodes", type=int, default=80)
    parser.add_argument("--perception", default="learned", choices=PERCEPTIONS,
                        help="the perception group (learned, its halves, gt), or gt_without_ids (GT detections "
                             "without the simulator's ids)")
    parser.add_argument("--min-pixels", type=int, default=4,
                        help="true pixels that count as in view (the detector's own floor for small objects)")
    parser.add_argument("--out", type=Path, default=None, help="path prefix for the .md and .json")
    args = parser.parse_args()
    records = watch(args.task, args.episodes, args.min_pixels, args.perception)
    text = markdown(args.task, records, args.min_pixels, args.perception)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(
            json.dumps({"task": args.task, "perception": args.perception, "min_pixels": args.min_pixels,
                    "episodes": records}, indent=1) + "\n")


if __name__ == "__main__":
    main()
