"""How well the learned perception sees: masks, depth and speed, on unseen and on seen rooms.

Masks are scored COCO-style with pycocotools (AP@0.5, AP@[.5:.95], per class, small
objects vs receptacles, recall at IoU 0.5 for the receptacles the paper's agent misses
most); depth by abs-rel, RMSE and delta<1.25 over every pixel with a true depth, with no
scale fitted; inference as the detector runs it (one frame, one thread, the folded network).

    pip install -e '.[bench]'
    python -m hiprl mode=dataset          # outputs/perception_data: val (seen rooms), test (unseen)
    python benchmarks/perception/quality.py --dataset outputs/perception_data \
        --out benchmarks/perception/quality.json

The weights are the shipped ones unless --checkpoint names others. The detector's
thresholds (min_score and the rest) are not applied to the masks scored here: AP ranks
every instance by its score, as COCO's evaluation does.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import statistics
import time
from pathlib import Path

import numpy as np
import torch
from pycocotools import mask as coco_mask
from pycocotools.coco import COCO
from pycocotools.cocoeval import COCOeval

from hiprl.ontology import IQUAD, IQUAD_CLASSES, SMALL_OBJECT_CLASSES
from hiprl.perception.dataset import FrameDataset
from hiprl.perception.learned import LearnedDetector, shipped_weights
from hiprl.sim.render import intrinsics

SPLITS = {"test": "unseen rooms (FloorPlan1-5)", "val": "seen rooms (FloorPlan6-30, held-out frames)"}
#: the receptacles whose misses cost the paper's learned agent most (IQUAD counts drawers as cabinets)
MISSED_MOST = ("Cabinet", "Fridge", "Microwave")
CATEGORIES = [{"id": index, "name": name} for index, name in enumerate(IQUAD_CLASSES) if index > 0]
SMALL_IDS = [c["id"] for c in CATEGORIES if c["name"] in SMALL_OBJECT_CLASSES]
RECEPTACLE_IDS = [c["id"] for c in CATEGORIES if c["name"] not in SMALL_OBJECT_CLASSES]


def _rle(mask: np.ndarray) -> dict:
    encoded = coco_mask.encode(np.asfortranarray(mask.astype(np.uint8)))
    encoded["counts"] = encoded["counts"].decode("ascii")
    return encoded


def _rgb_of(frame: dict) -> np.ndarray:
    """A dataset frame's image as the simulator renders it: (H, W, 3) uint8."""
    return (frame["rgb"].permute(1, 2, 0).numpy() * 255).round().astype(np.uint8)


def predict_split(detector: LearnedDetector, frames: FrameDataset, limit: int | None):
    """COCO ground truth and results for a split, and the depth errors' sums."""
    height, width = detector.image_size
    camera = intrinsics(width, height)
    images, annotations, results = [], [], []
    depth_sums = {"abs_rel": 0.0, "squared": 0.0, "delta1": 0, "pixels": 0}
    count = len(frames) if limit is None else min(limit, len(frames))
    for index in range(count):
        frame = frames[index]
        instances, depth = detector.predict(_rgb_of(frame), float(frame["pose"][3]), camera)
        images.append({"id": index, "height": height, "width": width})
        classes, labels = frame["classes"].numpy(), frame["instances"].numpy()
        for label in np.unique(labels[labels > 0]):
            mask = labels == label
            object_class = int(np.bincount(classes[mask]).argmax())
            if object_class == 0:
                continue
            encoded = _rle(mask)
            annotations.append({"id": len(annotations) + 1, "image_id": index, "category_id": object_class,
                                "segmentation": encoded, "area": float(mask.sum()), "iscrowd": 0,
                                "bbox": list(coco_mask.toBbox(encoded))})
        for instance in instances:
            results.append({"image_id": index, "category_id": int(instance.object_class),
                            "segmentation": _rle(instance.mask), "score": float(instance.score)})
        truth = frame["depth"][0].numpy()
        valid = np.isfinite(truth) & (truth > 0)
        predicted, true = depth[valid].astype(np.float64), truth[valid].astype(np.float64)
        depth_sums["abs_rel"] += float((np.abs(predicted - true) / true).sum())
        depth_sums["squared"] += float(((predicted - true) ** 2).sum())
        depth_sums["delta1"] += int((np.maximum(predicted / true, true / predicted) < 1.25).sum())
        depth_sums["pixels"] += int(valid.sum())
    return {"images": images, "annotations": annotations, "categories": CATEGORIES}, results, depth_sums


def coco_scores(truth: dict, results: list[dict]) -> dict:
    """AP@0.5 and AP@[.5:.95] overall, for small objects and receptacles, and per class; recall
    at IoU 0.5 per class (up to 100 detections a frame, every score)."""
    with contextlib.redirect_stdout(io.StringIO()):
        ground = COCO()
        ground.dataset = truth
        ground.createIndex()
        detections = ground.loadRes(results) if results else COCO()
    scores: dict = {}
    present = sorted({a["category_id"] for a in truth["annotations"]})

    def run(category_ids):
        evaluation = COCOeval(ground, detections, iouType="segm")
        evaluation.params.catIds = category_ids
        # One area range: COCO's small/medium/large are sized for 640-pixel images.
        evaluation.params.areaRng, evaluation.params.areaRngLbl = [[0, 1e10]], ["all"]
        with contextlib.redirect_stdout(io.StringIO()):  # pycocotools prints its progress
            evaluation.evaluate()
            evaluation.accumulate()
        precision = evaluation.eval["precision"][:, :, :, 0, -1]  # [iou, recall, class]
        recall = evaluation.eval["recall"][:, :, 0, -1]  # [iou, class]
        return precision, recall

    for name, ids in (("all", present), ("small_objects", [i for i in present if i in SMALL_IDS]),
                      ("receptacles", [i for i in present if i in RECEPTACLE_IDS])):
        precision, _ = run(ids)
        scores[name] = {"ap50": _mean(precision[0]), "ap": _mean(precision)}
    precision, recall = run(present)
    scores["per_class"] = {
        IQUAD_CLASSES[class_id]: {"ap50": _mean(precision[0, :, k]), "ap": _mean(precision[:, :, k]),
                                  "recall50": float(recall[0, k]) if recall[0, k] >= 0 else None,
                                  "instances": sum(a["category_id"] == class_id for a in truth["annotations"])}
        for k, class_id in enumerate(present)}
    return scores


def _mean(values: np.ndarray) -> float | None:
    values = values[values > -1]  # -1: no ground truth at that setting
    return float(values.mean()) if values.size else None


def inference_ms(detector: LearnedDetector, frames: FrameDataset, repeats: int) -> dict:
    """Per-frame wall time of `LearnedDetector.predict` (network and instance grouping) on one thread."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        height, width = detector.image_size
        camera = intrinsics(width, height)
        frame = frames[0]
        for _ in range(10):
            detector.predict(_rgb_of(frame), float(frame["pose"][3]), camera)
        times = []
        for index in range(repeats):
            frame = frames[index % len(frames)]
            rgb = _rgb_of(frame)
            start = time.perf_counter()
            detector.predict(rgb, float(frame["pose"][3]), camera)
            times.append((time.perf_counter() - start) * 1000)
    finally:
        torch.set_num_threads(threads)
    times.sort()
    return {"median_ms": statistics.median(times), "p95_ms": times[int(0.95 * (len(times) - 1))],
            "frames": repeats, "threads": 1}


def _cell(value: float | None, digits: int = 3) -> str:
    return "-" if value is None else f"{value:.{digits}f}"


def markdown(report: dict) -> str:
    """The report's tables: overall per split, then per class."""
    test, val = report["splits"]["test"], report["splits"]["val"]
    lines = [f"Weights `{report['checkpoint']}`, {'x'.join(map(str, report['image_size']))} images; "
             f"unseen: {test['frames']} frames, {test['instances']} instances; seen: {val['frames']} frames, "
             f"{val['instances']} instances.", "",
             "| | unseen rooms | seen rooms |", "|---|---|---|"]
    for group, label in (("all", "every class"), ("small_objects", "small objects"), ("receptacles", "receptacles")):
        for key, name in (("ap50", "AP@0.5"), ("ap", "AP@[.5:.95]")):
            lines.append(f"| mask {name}, {label} | {_cell(test['masks'][group][key])} | "
                         f"{_cell(val['masks'][group][key])} |")
    for name in MISSED_MOST:
        lines.append(f"| recall at IoU 0.5, {name} | {_cell(test['masks']['per_class'].get(name, {}).get('recall50'))} | "
                     f"{_cell(val['masks']['per_class'].get(name, {}).get('recall50'))} |")
    for key, name in (("abs_rel", "depth abs-rel"), ("rmse", "depth RMSE (m)"), ("delta1", "depth delta<1.25")):
        lines.append(f"| {name} | {_cell(test['depth'][key])} | {_cell(val['depth'][key])} |")
    timing = report["inference"]
    lines += ["", f"Inference (`LearnedDetector.predict`: network and instance grouping, one thread): median "
              f"{timing['median_ms']:.1f} ms, p95 {timing['p95_ms']:.1f} ms a frame over {timing['frames']} frames.",
              "", "| class | unseen AP@0.5 | unseen recall@0.5 | unseen instances | seen AP@0.5 | seen recall@0.5 |",
              "|---|---|---|---|---|---|"]
    for name in IQUAD_CLASSES[1:]:
        unseen, seen = test["masks"]["per_class"].get(name, {}), val["masks"]["per_class"].get(name, {})
        lines.append(f"| {name} | {_cell(unseen.get('ap50'))} | {_cell(unseen.get('recall50'))} | "
                     f"{unseen.get('instances', 0)} | {_cell(seen.get('ap50'))} | {_cell(seen.get('recall50'))} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="outputs/perception_data")
    parser.add_argument("--checkpoint", default=str(shipped_weights(IQUAD)))
    parser.add_argument("--frames", type=int, default=None, help="only the first N frames of each split")
    parser.add_argument("--timing-frames", type=int, default=300)
    parser.add_argument("--out", default=None, help="write the figures here as JSON")
    parser.add_argument("--markdown", default=None, help="write the tables here")
    args = parser.parse_args()
    torch.set_num_threads(2)
    detector = LearnedDetector(checkpoint=args.checkpoint)
    report: dict = {"checkpoint": Path(args.checkpoint).name, "image_size": list(detector.image_size), "splits": {}}
    for split, rooms in SPLITS.items():
        frames = FrameDataset(args.dataset, split, detector.image_size)
        truth, results, depth = predict_split(detector, frames, args.frames)
        pixels = max(depth["pixels"], 1)
        report["splits"][split] = {
            "rooms": rooms, "frames": len(truth["images"]), "instances": len(truth["annotations"]),
            "masks": coco_scores(truth, results),
            "depth": {"abs_rel": depth["abs_rel"] / pixels, "rmse": (depth["squared"] / pixels) ** 0.5,
                      "delta1": depth["delta1"] / pixels}}
        print(f"{split}: {json.dumps(report['splits'][split]['masks']['all'])} depth "
              f"{json.dumps(report['splits'][split]['depth'])}", flush=True)
    report["inference"] = inference_ms(detector, FrameDataset(args.dataset, "test", detector.image_size),
                                       args.timing_frames)
    print(f"inference: {json.dumps(report['inference'])}")
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1) + "\n")
    if args.markdown:
        Path(args.markdown).write_text(markdown(report))


if __name__ == "__main__":
    main()
