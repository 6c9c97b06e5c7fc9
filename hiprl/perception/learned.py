"""`perception=learned`: objects and depth predicted from RGB alone, lifted to 3D boxes.

The detector reads an observation's RGB image and the agent's pose, nothing
else (no masks, depth, ids or metadata from the simulator). One network
(`hiprl.perception.networks`) predicts per-pixel classes, instance centres
and metric depth from the image and the camera's pitch; instances are lifted to world boxes with the predicted
depth exactly as the GT detector lifts its masks with the true depth
(`box_of_pixels`). The same prediction is the agent's depth (`depth`, the
`DepthEstimator` protocol): the Navigator maps free space from it, so nothing
the agent knows comes from the simulator's depth camera.

Weights are a self-describing torch file (`WEIGHTS_FORMAT`) written by
`python -m hiprl mode=perception_train`; they carry the class list (the labels
of one vocabulary, hiprl.perception.labels), the vocabulary's name and the image
size they were trained for. The detector is built for the vocabulary of the
simulator it will see (IQUAD's kitchens by default, EQA's houses with
`simulator=house`): with no checkpoint named it loads that vocabulary's shipped
weights (`SHIPPED_WEIGHTS`), and weights for another vocabulary's classes or
another image size are refused when it is built, in one line naming the
commands that make the right ones. Detections are named in the vocabulary's
classes and carry the colour feature of their pixels, as the GT detector's do.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from scipy.ndimage import distance_transform_edt

from hiprl.artifacts import CheckpointError, read_checkpoint
from hiprl.errors import ConfigError
from hiprl.ontology import EQA, IQUAD, Vocabulary, is_receptacle_class
from hiprl.perception.colour import colour_feature, colour_pixels
from hiprl.perception.detector import DepthEstimator, Detection, box_of_pixels
from hiprl.perception.geometry import Intrinsics
from hiprl.perception.labels import describe_labels, label_classes, vocabulary_of_labels
from hiprl.perception.networks import (
    Instance,
    PerceptionNetwork,
    PerceptionNetworkConfig,
    extract_instances,
    floor_inverse_depth,
    fused_for_inference,
)
from hiprl.perception.scenes import family_of_vocabulary
from hiprl.resources import PACKAGE_DIR
from hiprl.sim.types import Observation

WEIGHTS_FORMAT = "hiprl-perception/1"
WEIGHTS_DIR = PACKAGE_DIR / "perception" / "weights"
#: The weights `perception=learned` loads when no checkpoint is named, by vocabulary.
SHIPPED_WEIGHTS: dict[str, Path] = {IQUAD.name: WEIGHTS_DIR / "perception.pt",
                                    EQA.name: WEIGHTS_DIR / "perception_eqa.pt"}
TRAIN_COMMAND = "python -m hiprl mode=perception_train"


def shipped_weights(vocabulary: Vocabulary) -> Path:
    """Where the package's weights for a vocabulary's classes are (or go)."""
    return SHIPPED_WEIGHTS[vocabulary.name]


def load_perception_weights(path: str | Path, image_size: Sequence[int] | None = None,
                            vocabulary: Vocabulary = IQUAD) -> tuple[PerceptionNetwork, dict[str, Any]]:
    """The trained network (eval mode) and the file's contents. CheckpointError, one line
    ending in the commands that make weights, when the file is missing, unreadable, of
    another format, for another vocabulary's classes or (when `image_size` is given) another
    image size."""
    path = Path(path)
    dataset = family_of_vocabulary(vocabulary).dataset_command
    how = (f"make weights for {describe_labels(vocabulary)} with `{dataset} mode.out=DIR` then "
           f"`{TRAIN_COMMAND} mode.dataset=DIR`, and copy its perception.pt to {shipped_weights(vocabulary)} "
           f"or name it with perception.checkpoint=PATH")
    contents = read_checkpoint(path, WEIGHTS_FORMAT, how, what="perception weights", weights_only=True)
    classes = list(contents.get("classes", ()))
    if classes != list(label_classes(vocabulary)):
        trained = vocabulary_of_labels(classes)
        what = describe_labels(trained) if trained is not None else f"the classes {classes}"
        raise CheckpointError(f"{path} was trained for {what}, not {describe_labels(vocabulary)} "
                              f"(the simulator's): {how}")
    trained_size = list(contents.get("image_size", ()))
    if len(trained_size) != 2:
        raise CheckpointError(f"{path} does not say the image size it was trained on: {how}")
    if image_size is not None and trained_size != list(image_size):
        height, width = image_size
        size = f"simulator.height={height} simulator.width={width}"
        raise CheckpointError(f"{path} was trained on {'x'.join(map(str, trained_size))} images, not {height}x{width} "
                              f"(the simulator's height x width): make weights for that size with "
                              f"`{dataset} mode.out=DIR {size}` then `{TRAIN_COMMAND} mode.dataset=DIR {size}`")
    try:
        network = PerceptionNetwork(PerceptionNetworkConfig.from_dict(contents["network"]))
        network.load_state_dict(contents["state_dict"])
    except (KeyError, TypeError, RuntimeError, ConfigError) as error:
        problem = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise CheckpointError(f"{path} does not hold a loadable perception network ({problem}): {how}") from None
    return network.eval(), contents


def interior_point(mask: np.ndarray) -> tuple[float, float]:
    """The image point (x, y in [0, 1]) an interaction names a predicted (H, W) mask's object
    by: its pixel farthest from the mask's edge (the nearest the mask's mean among equals). A
    predicted mask bleeds onto what surrounds the object and can join two objects into one; the
    pixel nearest its mean can then fall between them (on a counter, the gap between two doors),
    its deepest pixel stays on one of them."""
    height, width = mask.shape
    # Within the mask's bounding box: the zero ring the padding puts round it holds, for every
    # pixel inside, a background pixel at least as near as any outside it, so the distances
    # are the whole image's, and so is the result.
    row_span, col_span = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    top, left = int(row_span[0]), int(col_span[0])
    crop = mask[top:int(row_span[-1]) + 1, left:int(col_span[-1]) + 1]
    depth_inside = distance_transform_edt(np.pad(crop, 1))[1:-1, 1:-1]
    rows, cols = np.nonzero(depth_inside == depth_inside.max())
    rows, cols = rows + top, cols + left
    all_rows, all_cols = np.nonzero(mask)
    nearest = int(np.argmin((rows - all_rows.mean()) ** 2 + (cols - all_cols.mean()) ** 2))
    return (cols[nearest] + 0.5) / width, (rows[nearest] + 0.5) / height


class LearnedDetector:
    """Detections from RGB and pose: the trained network's instances lifted with its depth.

    `checkpoint`: the weights file to load (default: the weights shipped in the
    package for `vocabulary`). `image_size`: (height, width) the simulator
    renders; the weights must be for that size. Weights whose network reads
    `rgb_hires` (`input_scale` > 1) ask the simulator for that instead of
    `rgb`, and are refused where `hires_scale`, the simulator's, differs; weights whose masks and
    depth are finer than the camera (`output_scale` > 1) lift masks at that size, and every size
    in pixels below stays in the camera's pixels (scaled to the outputs'). `vocabulary`: the classes of the
    simulator's scenes (the config reads it from the simulator's class,
    hiprl.perception.labels.simulator_vocabulary); the weights must be for them,
    and detections are named in them. Instances below `min_score` (centre
    confidence times class probability) or `min_pixels` pixels are dropped, receptacles (and other
    large things: classes not among the small objects) below `min_receptacle_pixels` pixels too
    (None: `min_pixels`): a sliver of a cabinet is more often a false one (16, the best
    receptacle F1 in benchmarks/perception/operating_point.md), and below
    `min_receptacle_score` (None: `min_score`); `centre_threshold`,
    `centre_kernel` and `max_centres` choose the instance centres
    (`extract_instances`). With a `depth_estimator` (the depth camera's,
    `perception=learned_masks`) masks are lifted with its depth instead of the
    network's, and the Navigator maps with it too: learned masks, GT depth.
    `depth_relative_error`: the typical relative error of the network's depth, which the
    Navigator's height tests allow for when it maps free space from it.
    """

    def __init__(self, checkpoint: str | None = None, image_size: Sequence[int] | None = None,
                 vocabulary: Vocabulary = IQUAD, min_pixels: int = 4, min_score: float = 0.2,
                 min_receptacle_pixels: int | None = 16, min_receptacle_score: float | None = None,
                 centre_threshold: float = 0.1,
                 centre_kernel: int = 3, max_centres: int = 32,
                 depth_estimator: DepthEstimator | None = None, depth_relative_error: float = 0.1,
                 hires_scale: int | None = None):
        if min_pixels < 1:
            raise ValueError(f"min_pixels must be at least 1, got {min_pixels}")
        if min_receptacle_pixels is not None and min_receptacle_pixels < min_pixels:
            raise ValueError(f"min_receptacle_pixels must be at least min_pixels ({min_pixels}), "
                             f"got {min_receptacle_pixels}")
        for name, score in (("min_score", min_score), ("min_receptacle_score", min_receptacle_score)):
            if score is not None and not 0.0 <= score <= 1.0:
                raise ValueError(f"{name} must be in 0..1, got {score}")
        if centre_kernel < 1 or centre_kernel % 2 == 0:
            raise ValueError(f"centre_kernel must be an odd number of pixels, got {centre_kernel}")
        if max_centres < 1:
            raise ValueError(f"max_centres must be at least 1, got {max_centres}")
        if not 0.0 <= depth_relative_error < 1.0:
            raise ValueError(f"depth_relative_error must be in [0, 1), got {depth_relative_error}")
        if not isinstance(vocabulary, Vocabulary):
            raise ConfigError(f"perception.vocabulary={vocabulary!r}: expected a hiprl.ontology.Vocabulary "
                              "(conf/perception/learned.yaml reads the simulator's)")
        self.checkpoint = Path(checkpoint) if checkpoint is not None else shipped_weights(vocabulary)
        network, contents = load_perception_weights(self.checkpoint, image_size, vocabulary)
        self.vocabulary = vocabulary
        self.classes: tuple[str, ...] = label_classes(vocabulary)
        self.network = fused_for_inference(network)
        self.image_size: tuple[int, int] = tuple(contents["image_size"])
        # The image the network reads: the camera's, or its rgb_hires at input_scale times the size.
        self.input_scale = network.config.input_scale
        self.rgb_modality = network.config.rgb_modality
        # Masks and depth at output_scale times the image size: an area in the camera's pixels
        # covers output_scale ** 2 of theirs, a window output_scale times as many a side.
        self.output_scale = network.config.output_scale
        self.output_size: tuple[int, int] = (self.image_size[0] * self.output_scale,
                                             self.image_size[1] * self.output_scale)
        if self.input_scale > 1 and hires_scale is not None and hires_scale != self.input_scale:
            raise CheckpointError(f"{self.checkpoint} reads rgb_hires at {self.input_scale}x the camera's size, "
                                  f"the simulator renders it at {hires_scale}x: set simulator.hires_scale="
                                  f"{self.input_scale}")
        self.depth_modalities: tuple[str, ...] = (self.rgb_modality,)
        area = self.output_scale ** 2
        self.min_pixels, self.min_score = min_pixels * area, min_score
        self.min_receptacle_pixels = self.min_pixels if min_receptacle_pixels is None else min_receptacle_pixels * area
        self.min_receptacle_score = min_score if min_receptacle_score is None else min_receptacle_score
        self.centre_threshold, self.max_centres = centre_threshold, max_centres
        self.centre_kernel = centre_kernel // 2 * 2 * self.output_scale + 1
        self.depth_estimator = depth_estimator
        self.depth_relative_error = depth_relative_error
        extra = () if depth_estimator is None else tuple(depth_estimator.depth_modalities)
        self.modalities: tuple[str, ...] = tuple(dict.fromkeys((self.rgb_modality, *extra)))
        # The last observation seen and its prediction: the Observer asks for detections and
        # the Navigator for depth of the same view, and the network runs once for both.
        self._last: tuple[Observation, np.ndarray, list[Instance], np.ndarray] | None = None

    def predict(self, rgb: np.ndarray, horizon: float, intrinsics: Intrinsics) -> tuple[list[Instance], np.ndarray]:
        """The instances of one (sH, sW, 3) uint8 image (s the weights' `input_scale`, (H, W) their
        `image_size`) taken at camera pitch `horizon` (degrees, down) by the camera whose
        `intrinsics` at (H, W) these are, and its predicted z-depth in metres; masks and depth
        are at `output_size`, (oH, oW), o the weights' `output_scale`."""
        scale = self.input_scale
        size = (self.image_size[0] * scale, self.image_size[1] * scale)
        if rgb.shape != (*size, 3):
            raise ValueError(f"the learned detector's weights are for {size[0]}x{size[1]} "
                             f"RGB images, got an image of shape {tuple(rgb.shape)}")
        image = torch.from_numpy(np.ascontiguousarray(rgb)).permute(2, 0, 1).unsqueeze(0).float().div(255.0)
        floor = floor_inverse_depth(torch.tensor([float(horizon)]), tuple(v * scale for v in intrinsics), *size)
        with torch.inference_mode():
            outputs = self.network(image.contiguous(memory_format=torch.channels_last),
                                   floor.contiguous(memory_format=torch.channels_last))
        instances = extract_instances(outputs, self.centre_threshold, self.centre_kernel, self.max_centres,
                                      self.min_pixels)[0]
        depth = outputs["log_depth"][0, 0].exp().numpy().astype(np.float32)
        return instances, depth

    def _predicted(self, observation: Observation, intrinsics: Intrinsics) -> tuple[list[Instance], np.ndarray]:
        rgb = getattr(observation, self.rgb_modality)
        if rgb is None:
            raise ValueError(f"the learned detector needs an observation with {self.rgb_modality}")
        last = self._last
        if last is not None and last[0] is observation and last[1] is rgb:
            return last[2], last[3]
        instances, depth = self.predict(rgb, observation.pose.horizon, intrinsics)
        self._last = (observation, rgb, instances, depth)
        return instances, depth

    def _rgb_at_outputs(self, observation: Observation) -> np.ndarray:
        """The view at the masks' size, whose pixels a detection's colour is read from: the
        image the network read, the camera's, or rgb_hires averaged over each mask pixel's block."""
        if self.input_scale == self.output_scale:
            return getattr(observation, self.rgb_modality)
        if self.output_scale == 1 and observation.rgb is not None:
            return observation.rgb
        return block_mean(observation.rgb_hires, self.input_scale // self.output_scale).round().astype(np.uint8)

    def detect(self, observation: Observation, intrinsics: Intrinsics) -> list[Detection]:
        instances, depth = self._predicted(observation, intrinsics)
        if self.depth_estimator is not None:
            depth = self.depth_estimator.depth(observation, intrinsics)
            if depth is None:
                raise ValueError("the learned detector's depth_estimator gave no depth for this observation")
            if self.output_scale > 1:  # the camera's depth, nearest-neighbour, under the finer masks
                depth = np.repeat(np.repeat(depth, self.output_scale, axis=0), self.output_scale, axis=1)
        output_intrinsics = tuple(value * self.output_scale for value in intrinsics)
        detections, rgb = [], self._rgb_at_outputs(observation)
        for instance in instances:
            object_class = self.classes[instance.object_class]
            receptacle = is_receptacle_class(object_class)
            if instance.score < (self.min_receptacle_score if receptacle else self.min_score):
                continue
            instance_pixels = np.flatnonzero(instance.mask)
            if receptacle and instance_pixels.size < self.min_receptacle_pixels:
                continue
            lifted = box_of_pixels(instance_pixels, depth, observation.pose, output_intrinsics, self.min_pixels)
            if lifted is not None:
                box, pixels, _ = lifted
                detections.append(Detection(object_class, box, instance.score, pixels,
                                            point=interior_point(instance.mask),
                                            colour=colour_feature(colour_pixels(rgb, instance.mask))))
        return detections

    def depth(self, observation: Observation, intrinsics: Intrinsics) -> np.ndarray:
        """The predicted (H, W) float32 z-depth in metres of the observation's view, at the
        camera's size (finer outputs averaged over each camera pixel's block)."""
        depth = self._predicted(observation, intrinsics)[1]
        return depth if self.output_scale == 1 else block_mean(depth, self.output_scale)


def block_mean(image: np.ndarray, scale: int) -> np.ndarray:
    """(H, W, ...) float32 means over `scale` x `scale` blocks of an (sH, sW, ...) image."""
    height, width = image.shape[0] // scale, image.shape[1] // scale
    blocks = image.reshape(height, scale, width, scale, *image.shape[2:]).astype(np.float32)
    return blocks.mean(axis=(1, 3))
