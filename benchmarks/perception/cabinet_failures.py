"""Why cabinets are missed: each true cabinet instance classed by what the detector made of it.

    python benchmarks/perception/cabinet_failures.py [--checkpoint PATH] [--every 3]

Over every `--every`-th frame of the dataset's test (unseen rooms) and val (seen rooms) splits,
each true Cabinet instance (drawers included) is one of:
- matched: some predicted cabinet has IoU >= 0.5 with it;
- pixels missed: predicted cabinets cover under half of its pixels (labelled another class or
  background);
- merged: the prediction covering most of it covers at least half of it, and over 30% of
  another true cabinet too;
- split: the rest (its pixels are covered, but by several predictions, none of IoU 0.5).
Every instance the detector returns counts (no score or pixel floor), as in quality.py.
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np
from quality import dataset_image, rgb_of

from hiprl.ontology import IQUAD
from hiprl.perception.dataset import FrameDataset
from hiprl.perception.labels import label_classes
from hiprl.perception.learned import LearnedDetector, shipped_weights
from hiprl.sim.render import intrinsics

OUTCOMES = ("matched", "merged", "split", "pixels missed")


def outcome(truth: np.ndarray, others: list[np.ndarray], predicted: list[np.ndarray]) -> str:
    if any((truth & p).sum() / (truth | p).sum() >= 0.5 for p in predicted):
        return "matched"
    if sum((truth & p).sum() for p in predicted) < 0.5 * truth.sum():
        return "pixels missed"
    best = max(predicted, key=lambda p: (truth & p).sum())
    covers_most = (truth & best).sum() >= 0.5 * truth.sum()
    merged = covers_most and any((other & best).sum() > 0.3 * other.sum() for other in others)
    return "merged" if merged else "split"


def split_outcomes(detector: LearnedDetector, frames: FrameDataset, every: int) -> Counter:
    cabinet = label_classes(IQUAD).index("Cabinet")
    height, width = detector.image_size
    camera = intrinsics(width, height)
    counts: Counter = Counter()
    for index in range(0, len(frames), every):
        frame = frames[index]
        instances, _ = detector.predict(rgb_of(frame, dataset_image(detector)), float(frame["pose"][3]), camera)
        classes, labels = frame["classes"].numpy(), frame["instances"].numpy()
        truths = [labels == label for label in np.unique(labels[labels > 0])]
        truths = [mask for mask in truths if np.bincount(classes[mask]).argmax() == cabinet]
        predicted = [instance.mask for instance in instances if instance.object_class == cabinet]
        for i, truth in enumerate(truths):
            counts[outcome(truth, truths[:i] + truths[i + 1:], predicted)] += 1
    return counts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dataset", default="outputs/perception_data")
    parser.add_argument("--checkpoint", default=None, help="weights (default: the shipped ones)")
    parser.add_argument("--every", type=int, default=3, help="score every n-th frame")
    args = parser.parse_args()
    detector = LearnedDetector(checkpoint=args.checkpoint or str(shipped_weights(IQUAD)), min_score=0.0,
                               min_receptacle_pixels=4)
    print("| split | cabinets | " + " | ".join(OUTCOMES) + " |")
    print("|---|---|" + "---|" * len(OUTCOMES))
    for split, name in (("test", "unseen rooms"), ("val", "seen rooms")):
        counts = split_outcomes(detector, FrameDataset(args.dataset, split, detector.output_size), args.every)
        total = sum(counts.values())
        print(f"| {name} | {total} | " + " | ".join(f"{counts[o] / total:.1%}" for o in OUTCOMES) + " |")


if __name__ == "__main__":
    main()
