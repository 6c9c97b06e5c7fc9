"""Fusion without instance ids: how many knowledge records each true object becomes.

A detector that knows no ids (the learned one) leaves fusion only geometry to decide
whether a detection is an object seen before. This tours each unseen room (every second
reachable cell, four headings, horizons 0 and 30, doors closed), fuses every view's
detections into one knowledge state, and assigns each record to the true object of its
class its box overlaps most (3D IoU). Per detector and fusion rule it reports, for the
true objects some view detected: records per object, objects with no record, and records
that belong to no true object.

Detectors: `gt-ids` (GT masks, depth and ids: the reference, one record an object),
`gt-no-ids` (the same masks and depth, ids dropped: what geometry alone can do) and
`learned` (the shipped network). Fusion rules: `paper` (3D IoU 0.3 on the boxes) and
`overlap` (also merging when most of the smaller box lies in the larger), and `overlap-Nviews`
(the same, a detection without an id becoming a record only once N views have seen it).

    python benchmarks/perception/fusion.py --out benchmarks/perception/fusion.json
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from hiprl.knowledge import Box3D, GridFrame, KnowledgeState
from hiprl.ontology import IQUAD
from hiprl.perception import DetectionFusion, GroundTruthDetector
from hiprl.perception.learned import LearnedDetector, shipped_weights
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.sim.layout import TEST_SCENES
from hiprl.sim.types import GRID_SIZE, AgentPose

RULES = {"paper": {"merge_iou": 0.3, "merge_overlap": None},
         "overlap": {"merge_iou": 0.3, "merge_overlap": 0.5},
         "overlap-2views": {"merge_iou": 0.3, "merge_overlap": 0.5, "min_views": 2},
         "overlap-3views": {"merge_iou": 0.3, "merge_overlap": 0.5, "min_views": 3}}


class IdlessDetector(GroundTruthDetector):
    """GT masks and depth with the ids dropped."""

    def detect(self, observation, intrinsics):
        return [replace(d, instance_id=None) for d in super().detect(observation, intrinsics)]


def tour(sim: KitchenSimulator) -> list[AgentPose]:
    cells = sorted(sim.layout.cells)
    return [AgentPose(a * GRID_SIZE, b * GRID_SIZE, rotation, horizon)
            for a, b in cells if a % 2 == 0 and b % 2 == 0 for rotation in (0, 90, 180, 270) for horizon in (0, 30)]


def true_objects(sim: KitchenSimulator) -> dict[str, tuple[str, Box3D, bool]]:
    """Per object id: IQUAD class, box, whether it is a receptacle."""
    return {o.object_id: (o.iquad_type, Box3D(o.box_min, o.box_max), o.is_receptacle) for o in sim.metadata().objects}


def score(records, truth: dict[str, tuple[str, Box3D, bool]], detected: set[str]) -> dict:
    """Records per detected true object, detected objects left without a record, stray records."""
    per_object = {object_id: 0 for object_id in detected}
    stray = 0
    for object_class, box in records:
        overlaps = [(box.padded(0.05).iou(true_box.padded(0.05)), object_id)
                    for object_id, (true_class, true_box, _) in truth.items() if true_class == object_class]
        best = max(overlaps, default=(0.0, None))
        if best[0] > 0.0 and best[1] in per_object:
            per_object[best[1]] += 1
        else:
            stray += 1
    counts = np.array(list(per_object.values()))
    return {"objects": len(counts), "records_per_object": float(counts[counts > 0].mean()) if (counts > 0).any() else None,
            "missed": int((counts == 0).sum()), "stray_records": stray}


def run_room(scene: str, seed: int, detectors: dict, size: int) -> dict:
    with KitchenSimulator(scene, width=size, height=size) as sim:
        sim.reset(seed=seed, modalities=())
        truth, poses = true_objects(sim), tour(sim)
        states = {(name, rule): KnowledgeState(GridFrame.around(sim.layout.floor, margin=2))
                  for name in detectors for rule in RULES}
        fusions = {key: DetectionFusion(state.view, state.claim_detections(), **RULES[key[1]])
                   for key, state in states.items()}
        detected: set[str] = set()
        reference = GroundTruthDetector()
        for pose in poses:
            sim.teleport(pose)
            observation = sim.observe(("rgb", "depth", "segmentation"))
            detected |= {d.instance_id for d in reference.detect(observation, sim.intrinsics)}
            for name, detector in detectors.items():
                detections = detector.detect(observation, sim.intrinsics)
                for rule in RULES:
                    fusions[(name, rule)].integrate(detections)
        results = {}
        for (name, rule), state in states.items():
            records = [(k.receptacle_class, k.record.box) for k in state.view.receptacles()]
            objects = [(k.object_class, k.record.box) for k in state.view.objects()]
            results[f"{name}/{rule}"] = {
                "receptacles": score(records, truth, {i for i in detected if truth[i][2]}),
                "small_objects": score(objects, truth, {i for i in detected if not truth[i][2]})}
        return {"scene": scene, "seed": seed, "views": len(poses), "results": results}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", default=str(shipped_weights(IQUAD)))
    parser.add_argument("--seeds", type=int, default=2, help="spawn seeds per room")
    parser.add_argument("--size", type=int, default=64)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    detectors = {"gt-ids": GroundTruthDetector(), "gt-no-ids": IdlessDetector(),
                 "learned": LearnedDetector(checkpoint=args.checkpoint, image_size=[args.size, args.size])}
    rooms = [run_room(scene, seed, detectors, args.size) for scene in TEST_SCENES for seed in range(args.seeds)]
    summary = {}
    for key in rooms[0]["results"]:
        summary[key] = {}
        for kind in ("receptacles", "small_objects"):
            scored = [room["results"][key][kind] for room in rooms]
            objects = sum(s["objects"] for s in scored)
            records = sum(s["records_per_object"] * (s["objects"] - s["missed"]) for s in scored
                          if s["records_per_object"] is not None)
            summary[key][kind] = {"objects": objects,
                                  "records_per_object": records / max(objects - sum(s["missed"] for s in scored), 1),
                                  "missed": sum(s["missed"] for s in scored),
                                  "stray_records": sum(s["stray_records"] for s in scored)}
        print(key, json.dumps(summary[key]), flush=True)
    if args.out:
        Path(args.out).write_text(json.dumps({"summary": summary, "rooms": rooms}, indent=1) + "\n")


if __name__ == "__main__":
    main()
