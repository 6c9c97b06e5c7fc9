"""The learned detector's operating point: precision and recall of the instances it keeps, by its
two thresholds (`min_score`, `min_pixels`), chosen on seen rooms and checked on unseen ones.

AP (quality.py) ranks every instance the network returns; the agent instead acts on the
instances above `min_score` with at least `min_pixels` pixels. A false detection of a task's
class is an object the agent walks to, picks up or counts, and a missed one is an object it
has to see again from elsewhere. This sweep shows what each setting keeps: precision, recall
and F1 at IoU 0.5 for every class together and for each class group, on the val split
(held-out frames of the training rooms, where a setting would be chosen) and on the unseen
rooms. Matches are pycocotools' (COCO's greedy matching by score, one area range, up to 100
instances a frame), counted at each threshold.

    pip install -e '.[bench]'
    python -m hiprl mode=dataset mode.frames_per_room=1 mode.out=outputs/perception_data_eval  # val and test frames
    python benchmarks/perception/operating_point.py --dataset outputs/perception_data_eval \
        --out benchmarks/perception/operating_point.json --markdown benchmarks/perception/operating_point.md
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
from pathlib import Path

import numpy as np
import torch
from pycocotools import mask as coco_mask
from pycocotools.coco import COCO
from pycocotools.cocoeval import COCOeval
from quality import SCORING, detector_for, predict_split

from hiprl.perception.dataset import FrameDataset
from hiprl.perception.labels import label_classes

MIN_SCORES = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7)
MIN_PIXELS = (4, 8, 16)


def matches(truth: dict, results: list[dict]) -> dict[int, dict[str, np.ndarray | int]]:
    """Per category: the scores of its kept detections, whether each matched a true instance at
    IoU 0.5, and how many true instances there are."""
    with contextlib.redirect_stdout(io.StringIO()):
        ground = COCO()
        ground.dataset = truth
        ground.createIndex()
        detections = ground.loadRes(results) if results else COCO()
        evaluation = COCOeval(ground, detections, iouType="segm")
        evaluation.params.areaRng, evaluation.params.areaRngLbl = [[0, 1e10]], ["all"]
        evaluation.params.iouThrs = np.array([0.5])
        evaluation.evaluate()
    per_class: dict[int, dict] = {}
    for image in evaluation.evalImgs:
        if image is None:
            continue
        entry = per_class.setdefault(image["category_id"], {"scores": [], "matched": [], "truths": 0})
        kept = ~np.asarray(image["dtIgnore"][0], dtype=bool)
        entry["scores"].extend(np.asarray(image["dtScores"])[kept])
        entry["matched"].extend(np.asarray(image["dtMatches"][0])[kept] > 0)
        entry["truths"] += int((~np.asarray(image["gtIgnore"], dtype=bool)).sum())
    return {k: {"scores": np.array(v["scores"]), "matched": np.array(v["matched"], dtype=bool),
                "truths": v["truths"]} for k, v in per_class.items()}


def counts(per_class: dict, class_ids: list[int], min_score: float) -> dict[str, float]:
    true_positives = false_positives = truths = 0
    for class_id in class_ids:
        entry = per_class.get(class_id)
        if entry is None:
            continue
        kept = entry["scores"] >= min_score
        true_positives += int((kept & entry["matched"]).sum())
        false_positives += int((kept & ~entry["matched"]).sum())
        truths += entry["truths"]
    precision = true_positives / max(true_positives + false_positives, 1)
    recall = true_positives / max(truths, 1)
    f1 = 2 * precision * recall / (precision + recall) if precision + recall else 0.0
    return {"precision": precision, "recall": recall, "f1": f1, "false_positives": false_positives}


def sweep(truth: dict, results: list[dict], groups: dict[str, list[int]]) -> list[dict]:
    rows = []
    for min_pixels in MIN_PIXELS:
        # loadRes adds fields to what it is given: each evaluation gets fresh copies
        kept = [{key: r[key] for key in ("image_id", "category_id", "segmentation", "score")}
                for r in results if r["area"] >= min_pixels]
        per_class = matches(truth, kept)
        for min_score in MIN_SCORES:
            rows.append({"min_pixels": min_pixels, "min_score": min_score,
                         **{group: counts(per_class, ids, min_score) for group, ids in groups.items()}})
    return rows


def markdown(report: dict) -> str:
    group_names = list(report["groups"])
    best = ", ".join(f"{group} min_pixels {b['min_pixels']} min_score {b['min_score']}"
                     for group, b in report["best_on_val"].items())
    lines = [(f"Weights `{report['checkpoint']}`. Best F1 at IoU 0.5 on {report['splits']['val']['rooms']}: "
              f"{best}; the detector's settings in bold."), "",
             "| min_pixels | min_score | " + " | ".join(
                 f"{split} {group} P / R / F1" for split in ("val", "test") for group in group_names) + " |",
             "|---|---|" + "---|" * (2 * len(group_names))]
    for val_row, test_row in zip(report["splits"]["val"]["sweep"], report["splits"]["test"]["sweep"], strict=True):
        cells = [f"{row[g]['precision']:.2f} / {row[g]['recall']:.2f} / {row[g]['f1']:.3f}"
                 for row in (val_row, test_row) for g in group_names]
        marker = "**" if (val_row["min_pixels"], val_row["min_score"]) == report["detector"] else ""
        lines.append(f"| {marker}{val_row['min_pixels']}{marker} | {marker}{val_row['min_score']}{marker} | "
                     + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="outputs/perception_data")
    parser.add_argument("--checkpoint", default=None, help="weights (default: those shipped for the dataset's classes)")
    parser.add_argument("--frames", type=int, default=None, help="only the first N frames of each split")
    parser.add_argument("--out", default=None, help="write the figures here as JSON")
    parser.add_argument("--markdown", default=None, help="write the table here")
    args = parser.parse_args()
    torch.set_num_threads(2)
    detector, vocabulary, checkpoint = detector_for(args.dataset, args.checkpoint)
    names = label_classes(vocabulary)
    scoring = SCORING[vocabulary.name]
    groups = {"all": list(range(1, len(names)))}
    groups |= {label: [i for i, name in enumerate(names) if name in classes]
               for label, classes in scoring.groups.values()}
    report: dict = {"checkpoint": Path(checkpoint).name, "groups": list(groups), "splits": {}}
    for split, rooms in scoring.splits.items():
        truth, results, _ = predict_split(detector, FrameDataset(args.dataset, split, detector.output_size), args.frames)
        for result, area in zip(results, _areas(results), strict=True):
            result["area"] = area
        report["splits"][split] = {"rooms": rooms, "frames": len(truth["images"]),
                                   "instances": len(truth["annotations"]), "sweep": sweep(truth, results, groups)}
    report["detector"] = (detector.min_pixels, detector.min_score)
    report["best_on_val"] = {}
    for group in groups:
        best = max(report["splits"]["val"]["sweep"], key=lambda row, group=group: row[group]["f1"])
        report["best_on_val"][group] = {"min_pixels": best["min_pixels"], "min_score": best["min_score"]}
    print(json.dumps(report["best_on_val"]))
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1) + "\n")
    if args.markdown:
        Path(args.markdown).write_text(markdown(report))


def _areas(results: list[dict]) -> list[float]:
    return [float(coco_mask.area(result["segmentation"])) for result in results]


if __name__ == "__main__":
    main()
