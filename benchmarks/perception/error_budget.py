"""What the network's misses cost the agent: GT detections without ids, degraded to the network's recall.

    python benchmarks/perception/error_budget.py --task vsp --episodes 200 --out benchmarks/perception/error_budget_vsp

The learned agent loses to GT for two reasons that offline figures cannot weigh against each
other: what having no instance ids costs (fusion by geometry, locations on the map, acting by
image point), and what the network's errors cost. `target_seen.py` splits off the first: GT
detections with their ids taken away (`gt_without_ids`). This benchmark splits the second. It
runs the evaluation's agent on the evaluation's episodes with GT detections without ids, and
drops detections the way the network misses them, one kind of miss at a time: each class is
kept with the probability that the shipped network finds an instance of it at IoU 0.5 on the
unseen rooms' frames (`recall50` per class in `quality.json`). Misses are drawn per view (each
view on its own, the optimistic model: a cabinet missed here is seen from the next cell) or per
instance (an object missed once is missed for the whole episode, the pessimistic one: the
network fails on that cabinet's look). The truth is between the two.

What a degradation costs is its row against `none`; what the misses leave unexplained of the
learned agent's row (`results/`) is the network's other errors: stray detections, wrong classes,
merged and misplaced instances. Draws are seeded by (episode seed, view, instance), so a row is
the same on every run. Writes `<out>.md` and `<out>.json`.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
from pathlib import Path

from planner_episodes import evaluation_episodes
from scipy.stats import binomtest
from target_seen import WithoutIds

from hiprl.perception.detector import is_receptacle_class
from hiprl.runner.app import compose_app_config
from hiprl.runner.build import build, build_agent

QUALITY = Path(__file__).with_name("quality.json")
#: Which detections a degradation may drop: receptacles, small objects, or both.
KINDS = {"receptacles": (True,), "objects": (False,), "all": (True, False)}
DEGRADATIONS = ("none", *(f"{kind}_{unit}" for kind in KINDS for unit in ("views", "instances")))


def unseen_recall() -> dict[str, float]:
    """The shipped network's recall at IoU 0.5 per class on the unseen rooms' test frames."""
    per_class = json.loads(QUALITY.read_text())["splits"]["test"]["masks"]["per_class"]
    return {name: scores["recall50"] for name, scores in per_class.items()}


class DegradedDetector:
    """GT detections, each dropped with probability 1 - recall of its class when it is of the kind
    `degradation` names; per view or for the whole episode (drawn by the detection's id, which
    `WithoutIds` then takes away)."""

    def __init__(self, detector, degradation: str, recall: dict[str, float]):
        self.detector, self.recall = detector, recall
        kind, _, unit = degradation.partition("_")
        self.receptacle_kinds = KINDS.get(kind, ())
        self.per_instance = unit == "instances"
        self.episode_seed, self.view = 0, 0

    def __getattr__(self, name):  # modalities and the rest are the GT detector's
        return getattr(self.detector, name)

    def start(self, episode_seed: int) -> None:
        self.episode_seed, self.view = episode_seed, 0

    def _kept(self, detection) -> bool:
        if is_receptacle_class(detection.object_class) not in self.receptacle_kinds:
            return True
        view = "episode" if self.per_instance else self.view
        draw = random.Random(f"{self.episode_seed}:{view}:{detection.instance_id}").random()
        return draw < self.recall.get(detection.object_class, 1.0)

    def detect(self, observation, intrinsics):
        detections = self.detector.detect(observation, intrinsics)
        self.view += 1
        return [d for d in detections if self._kept(d)]


def run(task_name: str, controller: str, degradation: str, episodes: int, recall: dict[str, float]) -> list[dict]:
    cfg = compose_app_config([f"task={task_name}", f"controller={controller}", "perception=gt"])
    task, agent = build(cfg.task), build_agent(cfg.controller, cfg)
    detector = DegradedDetector(agent.perception, degradation, recall)
    agent.perception = WithoutIds(detector)
    rows = []
    for episode, simulator in evaluation_episodes(cfg, task, episodes):
        detector.start(episode.seed)
        outcome = agent.run_episode(simulator, task, episode)
        record = task.score(episode, outcome, simulator.metadata())
        rows.append({"scene": episode.scene, "seed": episode.seed, "success": bool(record.success),
                     "length": outcome.length, "status": outcome.status})
    return rows


def markdown(command: str, task_name: str, controller: str, episodes: int, results: dict[str, list[dict]]) -> str:
    base = results["none"]
    lines = [f"# What the network's misses cost: {controller}, {task_name.upper()}, first {episodes} unseen episodes",
             "", f"`{command}`", "",
             ("GT detections without ids; a degraded row drops detections of its kind with the probability that "
              "the shipped network misses their class on unseen rooms (quality.json, recall50), per view or per "
              "instance for the whole episode. Won / lost: episodes against `none`."), "",
             "| degradation | success | won / lost | sign test p | length |", "|---|---|---|---|---|"]
    for name, rows in results.items():
        won = sum(r["success"] and not b["success"] for r, b in zip(rows, base))
        lost = sum(b["success"] and not r["success"] for r, b in zip(rows, base))
        p = binomtest(won, won + lost).pvalue if won + lost else 1.0
        success = sum(r["success"] for r in rows) / len(rows)
        length = sum(r["length"] for r in rows) / len(rows)
        lines.append(f"| {name} | {success:.1%} | {won} / {lost} | {p:.3f} | {length:.1f} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", default="vsp", choices=("vsp", "iqa"))
    parser.add_argument("--controller", default="planner_only", choices=("planner_only", "hiprl"))
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--degradations", nargs="+", default=list(DEGRADATIONS), choices=DEGRADATIONS)
    parser.add_argument("--out", type=Path, default=None, help="path prefix for the .md and .json")
    args = parser.parse_args()
    recall = unseen_recall()
    degradations = ["none", *[d for d in args.degradations if d != "none"]]
    results = {}
    for degradation in degradations:
        results[degradation] = run(args.task, args.controller, degradation, args.episodes, recall)
        print(f"{degradation}: {sum(r['success'] for r in results[degradation])} of {args.episodes}", flush=True)
    command = " ".join(["python benchmarks/perception/error_budget.py", *sys.argv[1:]])
    text = markdown(command, args.task, args.controller, args.episodes, results)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(json.dumps(
            {"task": args.task, "controller": args.controller, "recall": recall, "results": results}, indent=1) + "\n")


if __name__ == "__main__":
    main()
