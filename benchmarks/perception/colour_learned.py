"""How well colours are named from the learned network's masks, read whole or from their interior.

Every object of the first HOUSES unseen houses is seen from up to VIEWS of its viewing poses
(drawn by the house, the object and the seed) at 64x64. The learned detector's network
(`perception_eqa.pt`) predicts that view's instances; the one overlapping the object's true
mask most, at IoU 0.5 or more, is its detection. Its colour is named by the shipped namer
from the pixels of the true mask, of the whole predicted mask, and of the predicted mask's
interior (`colour_pixels`, what `perception=learned` reads).

    python benchmarks/perception/colour_learned.py --markdown benchmarks/perception/colour_learned.md
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from hiprl.ontology import EQA
from hiprl.perception.colour import MIN_PIXELS, ColourNamer, colour_feature, colour_pixels, object_views
from hiprl.perception.learned import LearnedDetector
from hiprl.sim.house_layout import UNSEEN_HOUSES, house_name
from hiprl.sim.render import intrinsics

SIZE = 64
MATCH_IOU = 0.5
READINGS = ("true mask", "predicted mask, whole", "predicted mask, interior")


def measure(houses: int, views: int, seed: int) -> dict:
    torch.set_num_threads(1)
    namer = ColourNamer.load()
    detector = LearnedDetector(image_size=(SIZE, SIZE), vocabulary=EQA)
    camera = intrinsics(SIZE, SIZE)  # the houses' camera, as the simulator renders it
    right = dict.fromkeys(READINGS, 0)
    seen = matched = 0
    for index in range(houses):
        for obj, view, truth in object_views(house_name("unseen", index), views, seed, SIZE):
            seen += 1
            instances, _ = detector.predict(view.rgb, view.pose.horizon, camera)
            overlaps = [(instance.mask & truth).sum() / (instance.mask | truth).sum() for instance in instances]
            if not overlaps or max(overlaps) < MATCH_IOU:
                continue
            matched += 1
            predicted = instances[int(np.argmax(overlaps))].mask
            pixels = (view.rgb[truth], view.rgb[predicted], colour_pixels(view.rgb, predicted))
            for reading, chosen in zip(READINGS, pixels):
                right[reading] += namer.name(colour_feature(chosen)) == obj.colour
    return {"houses": houses, "views_per_object": views, "seed": seed, "views": seen, "matched": matched,
            "match_iou": MATCH_IOU, "accuracy": {reading: right[reading] / max(matched, 1) for reading in READINGS}}


def markdown(result: dict) -> str:
    summary = (f"The first {result['houses']} unseen houses, up to {result['views_per_object']} views an object "
               f"(seed {result['seed']}), 64x64: {result['views']} views with the object's true mask of at least "
               f"{MIN_PIXELS} pixels, {result['matched']} of them with a predicted instance at IoU >= "
               f"{result['match_iou']}, on which:")
    lines = ["```bash", "python benchmarks/perception/colour_learned.py --markdown benchmarks/perception/colour_learned.md",
             "```", "", summary, "", "| colour read from | named right |", "|---|---|"]
    lines += [f"| {reading} | {accuracy:.3f} |" for reading, accuracy in result["accuracy"].items()]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--houses", type=int, default=UNSEEN_HOUSES)
    parser.add_argument("--views", type=int, default=2)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--markdown", type=Path)
    args = parser.parse_args()
    result = measure(args.houses, args.views, args.seed)
    print(json.dumps(result, indent=2))
    if args.markdown:
        args.markdown.write_text(markdown(result))
        args.markdown.with_suffix(".json").write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
