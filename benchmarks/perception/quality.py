"""How well the learned perception sees: masks, depth and speed, on unseen and on seen rooms.

Masks are scored COCO-style with pycocotools (AP@0.5, AP@[.5:.95], per class, small
objects vs receptacles, recall at IoU 0.5 for the receptacles the paper's agent misses
most); depth by abs-rel, RMSE and delta<1.25 over every pixel with a true depth, with no
scale fitted; inference as the detector runs it (one frame, one thread, the folded network).

    pip install -e '.[bench]'
    python -m hiprl mode=dataset          # outputs/perception_data: val (seen rooms), test (unseen)
    python benchmarks/perception/quality.py --dataset outputs/perception_data \
        --out benchmarks/perception/quality.json

The classes are the dataset's (its manifest says which vocabulary: IQUAD's kitchens, or EQA's
houses from `python -m hiprl mode=dataset simulator=house`), and the weights the ones shipped
for them unless --checkpoint names others. Masks and depth are scored at the dataset's size:
weights that predict finer than it (`network.output_scale`) have each block of their masks
taken by majority and their depth averaged, so that they are scored on the same frames and
labels as weights that predict at the camera's size. The detector's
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
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from pycocotools import mask as coco_mask
from pycocotools.coco import COCO
from pycocotools.cocoeval import COCOeval

from hiprl.ontology import DOORWAY, EQA, IQUAD, Vocabulary
from hiprl.perception.dataset import FrameDataset, open_dataset
from hiprl.perception.labels import label_classes, vocabulary_of_labels
from hiprl.perception.learned import LearnedDetector, block_mean, shipped_weights
from hiprl.sim.render import intrinsics


@dataclass(frozen=True)
class Scoring:
    """What the report shows of one vocabulary: its splits' names, the class groups scored
    together, and the classes whose recall is shown on its own."""

    splits: dict[str, str]
    groups: dict[str, tuple[str, set[str]]]  # key -> (label, classes)
    recalled: tuple[str, ...]


SCORING = {
    IQUAD.name: Scoring(
        {"test": "unseen rooms (FloorPlan1-5)", "val": "seen rooms (FloorPlan6-30, held-out frames)"},
        {"small_objects": ("small objects", set(IQUAD.object_classes)),
         "receptacles": ("receptacles", set(IQUAD.receptacle_classes))},
        # the receptacles whose misses cost the paper's learned agent most (IQUAD counts drawers as cabinets)
        ("Cabinet", "Fridge", "Microwave")),
    EQA.name: Scoring(
        {"test": "unseen houses (house-unseen-0..67)", "val": "seen houses (training houses, held-out frames)"},
        {"furniture": ("furniture", set(EQA.classes) - {DOORWAY}), "doorways": ("doorways", {DOORWAY})},
        # what the EQA Planner's goal looks through, and the large classes questions ask most about
        (DOORWAY, "sofa", "bed", "table")),
}


def _rle(mask: np.ndarray) -> dict:
    encoded = coco_mask.encode(np.asfortranarray(mask.astype(np.uint8)))
    encoded["counts"] = encoded["counts"].decode("ascii")
    return encoded


def rgb_of(frame: dict, modality: str = "rgb") -> np.ndarray:
    """A dataset frame's image as the simulator renders it, (H, W, 3) uint8: the frame's own, or
    with modality="rgb_hires" the finer one (`dataset_image`)."""
    return (frame[modality].permute(1, 2, 0).numpy() * 255).round().astype(np.uint8)


def dataset_image(detector: LearnedDetector, label_size: tuple[int, int] | None = None) -> str:
    """Which image of a dataset whose labels are `label_size` (default: the detector's
    `output_size`) its network reads: `rgb` where that is the image it reads, else `rgb_hires`."""
    label_size = detector.output_size if label_size is None else label_size
    read = detector.image_size[0] * detector.input_scale
    return "rgb" if label_size[0] == read else "rgb_hires"


def label_size_of(detector: LearnedDetector, dataset: str) -> tuple[int, int]:
    """The size of a dataset's labels, which must be the detector's camera size times a power of
    two up to its `output_scale` (the sizes its outputs can be brought down to)."""
    size = tuple(open_dataset(dataset).image_size)
    fits = [tuple(side * 2 ** k for side in detector.image_size)
            for k in range(detector.output_scale.bit_length())]
    if size not in fits:
        raise SystemExit(f"{dataset} holds {size[0]}x{size[1]} frames; these weights predict at "
                         f"{'x'.join(map(str, detector.output_size))} for a "
                         f"{'x'.join(map(str, detector.image_size))} camera and can be scored at "
                         f"{', '.join('x'.join(map(str, f)) for f in fits)}")
    return size


def _coarser(mask: np.ndarray, factor: int) -> np.ndarray:
    """A mask at 1/factor of its size: each block's majority (half or more of its pixels)."""
    return mask if factor == 1 else block_mean(mask, factor) >= 0.5


def categories(vocabulary: Vocabulary) -> list[dict]:
    return [{"id": index, "name": name} for index, name in enumerate(label_classes(vocabulary)) if index > 0]


def predict_split(detector: LearnedDetector, frames: FrameDataset, limit: int | None):
    """COCO ground truth and results for a split, and the depth errors' sums, at the frames' size."""
    height, width = detector.image_size
    camera = intrinsics(width, height)
    height, width = frames.manifest.image_size
    factor = detector.output_size[0] // height  # the outputs are this many times the labels' size
    image = dataset_image(detector, (height, width))
    images, annotations, results = [], [], []
    depth_sums = {"abs_rel": 0.0, "squared": 0.0, "delta1": 0, "pixels": 0}
    count = len(frames) if limit is None else min(limit, len(frames))
    for index in range(count):
        frame = frames[index]
        instances, depth = detector.predict(rgb_of(frame, image), float(frame["pose"][3]), camera)
        if factor > 1:
            depth = block_mean(depth, factor)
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
            mask = _coarser(instance.mask, factor)
            if mask.any():
                results.append({"image_id": index, "category_id": int(instance.object_class),
                                "segmentation": _rle(mask), "score": float(instance.score)})
        truth = frame["depth"][0].numpy()
        valid = np.isfinite(truth) & (truth > 0)
        predicted, true = depth[valid].astype(np.float64), truth[valid].astype(np.float64)
        depth_sums["abs_rel"] += float((np.abs(predicted - true) / true).sum())
        depth_sums["squared"] += float(((predicted - true) ** 2).sum())
        depth_sums["delta1"] += int((np.maximum(predicted / true, true / predicted) < 1.25).sum())
        depth_sums["pixels"] += int(valid.sum())
    return {"images": images, "annotations": annotations, "categories": categories(detector.vocabulary)}, \
        results, depth_sums


def coco_scores(truth: dict, results: list[dict], vocabulary: Vocabulary) -> dict:
    """AP@0.5 and AP@[.5:.95] overall, for each of the vocabulary's class groups, and per class;
    recall at IoU 0.5 per class (up to 100 detections a frame, every score)."""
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

    names = label_classes(vocabulary)
    groups = {key: [i for i in present if names[i] in classes]
              for key, (_, classes) in SCORING[vocabulary.name].groups.items()}
    for name, ids in (("all", present), *groups.items()):
        precision, _ = run(ids)
        scores[name] = {"ap50": _mean(precision[0]), "ap": _mean(precision)}
    precision, recall = run(present)
    scores["per_class"] = {
        names[class_id]: {"ap50": _mean(precision[0, :, k]), "ap": _mean(precision[:, :, k]),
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
        image = dataset_image(detector, tuple(frames.manifest.image_size))
        frame = frames[0]
        for _ in range(10):
            detector.predict(rgb_of(frame, image), float(frame["pose"][3]), camera)
        times = []
        for index in range(repeats):
            frame = frames[index % len(frames)]
            rgb = rgb_of(frame, image)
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
    vocabulary = next(v for v in (IQUAD, EQA) if v.name == report.get("vocabulary", IQUAD.name))
    scoring = SCORING[vocabulary.name]
    scenes = "rooms" if vocabulary is IQUAD else "houses"
    reads = f" (the network reads rgb_hires at {'x'.join(map(str, report['input_size']))})" \
        if "input_size" in report else ""
    if "output_size" in report:
        reads += (f", predicting at {'x'.join(map(str, report['output_size']))} and scored at "
                  f"{'x'.join(map(str, report['scored_size']))}")
    lines = [f"Weights `{report['checkpoint']}`, {'x'.join(map(str, report['image_size']))} images{reads}; "
             f"unseen: {test['frames']} frames, {test['instances']} instances; seen: {val['frames']} frames, "
             f"{val['instances']} instances.", "",
             f"| | unseen {scenes} | seen {scenes} |", "|---|---|---|"]
    for group, label in (("all", "every class"), *((key, label) for key, (label, _) in scoring.groups.items())):
        for key, name in (("ap50", "AP@0.5"), ("ap", "AP@[.5:.95]")):
            lines.append(f"| mask {name}, {label} | {_cell(test['masks'][group][key])} | "
                         f"{_cell(val['masks'][group][key])} |")
    for name in scoring.recalled:
        lines.append(f"| recall at IoU 0.5, {name} | {_cell(test['masks']['per_class'].get(name, {}).get('recall50'))} | "
                     f"{_cell(val['masks']['per_class'].get(name, {}).get('recall50'))} |")
    for key, name in (("abs_rel", "depth abs-rel"), ("rmse", "depth RMSE (m)"), ("delta1", "depth delta<1.25")):
        lines.append(f"| {name} | {_cell(test['depth'][key])} | {_cell(val['depth'][key])} |")
    timing = report["inference"]
    lines += ["", f"Inference (`LearnedDetector.predict`: network and instance grouping, one thread): median "
              f"{timing['median_ms']:.1f} ms, p95 {timing['p95_ms']:.1f} ms a frame over {timing['frames']} frames.",
              "", "| class | unseen AP@0.5 | unseen recall@0.5 | unseen instances | seen AP@0.5 | seen recall@0.5 |",
              "|---|---|---|---|---|---|"]
    for name in label_classes(vocabulary)[1:]:
        unseen, seen = test["masks"]["per_class"].get(name, {}), val["masks"]["per_class"].get(name, {})
        lines.append(f"| {name} | {_cell(unseen.get('ap50'))} | {_cell(unseen.get('recall50'))} | "
                     f"{unseen.get('instances', 0)} | {_cell(seen.get('ap50'))} | {_cell(seen.get('recall50'))} |")
    return "\n".join(lines) + "\n"


def detector_for(dataset: str, checkpoint: str | None) -> tuple[LearnedDetector, Vocabulary, str]:
    """The detector to score on a dataset: its vocabulary from the dataset's labels, and the
    weights named or else those shipped for that vocabulary."""
    vocabulary = vocabulary_of_labels(open_dataset(dataset).classes)
    if vocabulary is None:
        raise SystemExit(f"{dataset} is labelled in no vocabulary hiprl knows")
    checkpoint = checkpoint or str(shipped_weights(vocabulary))
    return LearnedDetector(checkpoint=checkpoint, vocabulary=vocabulary), vocabulary, checkpoint


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="outputs/perception_data")
    parser.add_argument("--checkpoint", default=None, help="weights (default: those shipped for the dataset's classes)")
    parser.add_argument("--frames", type=int, default=None, help="only the first N frames of each split")
    parser.add_argument("--timing-frames", type=int, default=300)
    parser.add_argument("--out", default=None, help="write the figures here as JSON")
    parser.add_argument("--markdown", default=None, help="write the tables here")
    args = parser.parse_args()
    torch.set_num_threads(2)
    detector, vocabulary, checkpoint = detector_for(args.dataset, args.checkpoint)
    report: dict = {"checkpoint": Path(checkpoint).name, "image_size": list(detector.image_size), "splits": {}}
    if vocabulary is not IQUAD:  # the kitchens' report keeps its fields as they were
        report["vocabulary"] = vocabulary.name
    if detector.input_scale > 1:  # and so do reports of networks that read the camera's image
        report["input_size"] = [side * detector.input_scale for side in detector.image_size]
    label_size = label_size_of(detector, args.dataset)
    if detector.output_scale > 1:  # or predict at its size
        report["output_size"], report["scored_size"] = list(detector.output_size), list(label_size)
    for split, rooms in SCORING[vocabulary.name].splits.items():
        frames = FrameDataset(args.dataset, split, label_size)
        truth, results, depth = predict_split(detector, frames, args.frames)
        pixels = max(depth["pixels"], 1)
        report["splits"][split] = {
            "rooms": rooms, "frames": len(truth["images"]), "instances": len(truth["annotations"]),
            "masks": coco_scores(truth, results, vocabulary),
            "depth": {"abs_rel": depth["abs_rel"] / pixels, "rmse": (depth["squared"] / pixels) ** 0.5,
                      "delta1": depth["delta1"] / pixels}}
        print(f"{split}: {json.dumps(report['splits'][split]['masks']['all'])} depth "
              f"{json.dumps(report['splits'][split]['depth'])}", flush=True)
    report["inference"] = inference_ms(detector, FrameDataset(args.dataset, "test", label_size),
                                       args.timing_frames)
    print(f"inference: {json.dumps(report['inference'])}")
    if args.out:
        Path(args.out).write_text(json.dumps(report, indent=1) + "\n")
    if args.markdown:
        Path(args.markdown).write_text(markdown(report))


if __name__ == "__main__":
    main()
