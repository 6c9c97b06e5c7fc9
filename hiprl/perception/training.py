"""`mode=perception_train`: the perception network trained on a frame dataset's train split.

Every hyperparameter is a field of `PerceptionTrainingConfig`, mirrored by
`conf/perception_training/default.yaml` (another file there with
`mode.settings=NAME`); any one is overridden as `+mode.training.KEY=VALUE`
(`+mode.training.network.KEY=...`, `+mode.training.augmentation.KEY=...`).

The network's classes are the dataset's: its manifest's class list, the
labels of one vocabulary (hiprl.perception.labels: IQUAD's for the kitchens,
EQA's for the houses), so `network.classes` is left unset (null) and the
weights record the list and the vocabulary's name. The network sees each
frame's image and its camera's pitch (the pose's horizon, as
`floor_inverse_depth`), as the learned detector gives them.
The loop, in order: class weights from the training frames' pixel counts;
then per step a batch (shuffled per epoch), colour jitter and horizontal
flips (flipping every target with the image, so geometry stays right), the
losses (class-balanced cross entropy, centre heatmap MSE and offset L1 of
the instance head, L1 plus a scale-invariant term on log-depth), one Adam
step under a warm-up-then-cosine schedule; every epoch, validation on the
val split (mean IoU, per-class pixel recall, depth abs-rel, RMSE,
delta<1.25); every `checkpoint_every` steps and every epoch, a checkpoint.

Resuming: all randomness after initialisation (batch order, augmentation) is
a function of (seed, epoch, frame index), so a checkpoint holding the model,
optimiser, schedule, step, torch's RNG state and the open logging window is
enough for a run restarted on the same directory to reach exactly the
weights of an uninterrupted one.

Outputs in the run directory: `training_checkpoint.pt` (to resume),
`learning_curve.jsonl`/`.csv` (training rows every `log_every` steps,
validation rows every epoch, with a recall column per class) and
`perception.pt`, the final weights that `hiprl.perception.learned.LearnedDetector`
loads (`weights_only=True`).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import time
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from omegaconf import OmegaConf
from torch.nn import functional as F
from torch.utils.data import DataLoader, Dataset
from tqdm import tqdm

from hiprl.artifacts import CurveWriter, ExperimentLogger, read_checkpoint, save_checkpoint
from hiprl.config import from_mapping
from hiprl.errors import ConfigError
from hiprl.ontology import IQUAD_CLASSES, Vocabulary
from hiprl.perception.labels import VOCABULARIES, describe_labels, vocabulary_of_labels
from hiprl.perception.learned import WEIGHTS_FORMAT
from hiprl.perception.networks import (
    PerceptionNetwork,
    PerceptionNetworkConfig,
    floor_inverse_depth,
    instance_targets,
)
from hiprl.perception.scenes import DATASET_COMMAND
from hiprl.resources import CONF_DIR
from hiprl.sim.render import intrinsics

SETTINGS_DIR = CONF_DIR / "perception_training"
TRAINING_FORMAT = "hiprl-perception-training/1"
TRAINING_CHECKPOINT = "training_checkpoint.pt"
WEIGHTS_NAME = "perception.pt"
LOSSES: tuple[str, ...] = ("loss", "class_loss", "centre_loss", "offset_loss", "depth_loss")


def curve_fields(classes: Sequence[str]) -> tuple[str, ...]:
    """The learning curve's columns for a network of these classes."""
    return ("step", "epoch", "wall_seconds", "learning_rate", *LOSSES,
            "val_mean_iou", "val_mean_recall", "val_depth_abs_rel", "val_depth_rmse", "val_depth_delta1",
            *(f"val_recall_{name}" for name in classes))


def _check_field_types(config: Any, where: str) -> None:
    """Numbers and flags of the wrong type fail here in one line, not deep inside torch."""
    hints = typing.get_type_hints(type(config))
    for item in dataclasses.fields(config):
        expected, value = hints[item.name], getattr(config, item.name)
        if expected is bool:
            valid = isinstance(value, bool)
        elif expected is int:
            valid = isinstance(value, int) and not isinstance(value, bool)
        elif expected is float:
            valid = isinstance(value, (int, float)) and not isinstance(value, bool)
        else:
            continue
        if not valid:
            raise ConfigError(f"{where}.{item.name}={value!r}: expected {expected.__name__}")


@dataclass(frozen=True)
class AugmentationConfig:
    """Colour jitter (rooms differ in materials and light) and flips; nothing that moves pixels
    off their depth, so the depth and instance targets stay exact."""

    flip_probability: float = 0.5  # horizontal flip of the image and every target
    brightness: float = 0.25  # intensity scaled by a factor drawn from 1 +- brightness
    contrast: float = 0.25  # deviation from the mean grey scaled by 1 +- contrast
    saturation: float = 0.3  # deviation from each pixel's grey scaled by 1 +- saturation
    hue: float = 0.05  # hue circle turned by up to +- this many turns

    def __post_init__(self) -> None:
        _check_field_types(self, "augmentation")
        if not 0.0 <= self.flip_probability <= 1.0:
            raise ConfigError(f"augmentation.flip_probability={self.flip_probability}: must be in 0..1")
        for name in ("brightness", "contrast", "saturation"):
            if not 0.0 <= getattr(self, name) < 1.0:
                raise ConfigError(f"augmentation.{name}={getattr(self, name)}: must be in [0, 1)")
        if not 0.0 <= self.hue <= 0.5:
            raise ConfigError(f"augmentation.hue={self.hue}: must be in 0..0.5 turns")


@dataclass(frozen=True)
class PerceptionTrainingConfig:
    seed: int = 0  # initial weights, batch order and augmentation
    epochs: int = 5
    batch_size: int = 32
    learning_rate: float = 2e-3  # Adam's, reached after the warm-up
    final_learning_rate: float = 2e-5  # where the cosine schedule ends
    warmup_steps: int = 200  # linear warm-up from 0
    weight_decay: float = 1e-5
    gradient_clip: float = 5.0  # gradients' global norm is clipped to this
    class_weight_power: float = 0.5  # class weights (median frequency / frequency) ** power; 0: plain CE
    max_class_weight: float = 10.0  # and at most this (a class absent from the counted frames gets it)
    class_weight_frames: int = 2000  # training frames, evenly spaced, whose pixels are counted
    centre_sigma: float = 2.0  # pixels: the Gaussian around each object centre in the heatmap target
    centre_loss_weight: float = 100.0  # MSE over all pixels is small: the heatmap is mostly zero
    offset_loss_weight: float = 0.05  # L1 in pixels over object pixels
    depth_loss_weight: float = 1.0
    depth_scale_invariant_weight: float = 0.5  # variance of the log-depth error per image (relative depth)
    augmentation: AugmentationConfig = field(default_factory=AugmentationConfig)
    # classes unset: the training dataset's
    network: PerceptionNetworkConfig = field(default_factory=functools.partial(PerceptionNetworkConfig, classes=None))
    checkpoint_every: int = 200  # steps; every epoch's end is a checkpoint too
    log_every: int = 20  # steps averaged into one learning-curve row
    loader_workers: int = 0  # DataLoader processes; the order of batches does not depend on it
    threads: int = 2  # torch threads (fixed, so that the same command gives the same weights)
    progress: bool = True  # a progress bar over steps

    def __post_init__(self) -> None:
        _check_field_types(self, "training")
        at_least = {"epochs": 1, "batch_size": 1, "class_weight_frames": 1, "checkpoint_every": 1,
                    "log_every": 1, "threads": 1, "warmup_steps": 0, "loader_workers": 0}
        for name, minimum in at_least.items():
            if getattr(self, name) < minimum:
                raise ConfigError(f"training.{name}={getattr(self, name)}: must be at least {minimum}")
        positive = ("learning_rate", "gradient_clip", "max_class_weight", "centre_sigma")
        non_negative = ("final_learning_rate", "weight_decay", "class_weight_power", "centre_loss_weight",
                        "offset_loss_weight", "depth_loss_weight", "depth_scale_invariant_weight")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ConfigError(f"training.{name}={getattr(self, name)}: must be positive")
        for name in non_negative:
            if getattr(self, name) < 0:
                raise ConfigError(f"training.{name}={getattr(self, name)}: must not be negative")
        if self.final_learning_rate > self.learning_rate:
            raise ConfigError(f"training.final_learning_rate={self.final_learning_rate}: must not exceed "
                              f"learning_rate={self.learning_rate}")

    def for_classes(self, classes: Sequence[str]) -> tuple[PerceptionTrainingConfig, Vocabulary]:
        """These settings with the network's classes those of a dataset's class list, and the
        vocabulary the list labels; a one-line ConfigError for a list of no vocabulary, or a
        `network.classes` set to another number."""
        vocabulary = vocabulary_of_labels(classes)
        if vocabulary is None:
            known = " or ".join(describe_labels(v) for v in VOCABULARIES.values())
            raise ConfigError(f"the dataset labels {len(classes)} classes ({', '.join(classes)}), not {known}: "
                              f"make one with `{DATASET_COMMAND}`")
        if self.network.classes not in (None, len(classes)):
            raise ConfigError(f"network.classes={self.network.classes}: the dataset labels "
                              f"{describe_labels(vocabulary)} (background included); leave it unset (null) "
                              "to take the dataset's")
        network = dataclasses.replace(self.network, classes=len(classes))
        return dataclasses.replace(self, network=network), vocabulary

    def to_dict(self) -> dict[str, Any]:
        return json.loads(json.dumps(dataclasses.asdict(self)))


def load_training_config(settings: str = "default", overrides: Mapping[str, Any] | None = None) -> PerceptionTrainingConfig:
    """conf/perception_training/<settings>.yaml with `overrides` merged over it."""
    path = SETTINGS_DIR / f"{settings}.yaml"
    if not path.is_file():
        available = ", ".join(sorted(p.stem for p in SETTINGS_DIR.glob("*.yaml")))
        raise ConfigError(f"no perception training settings {path.name} in {SETTINGS_DIR} (available: {available})")
    merged = OmegaConf.merge(OmegaConf.load(path), OmegaConf.create(dict(overrides or {})))
    return from_mapping(PerceptionTrainingConfig, OmegaConf.to_container(merged, resolve=True), "training")


def _seed_of(*parts: int) -> int:
    """A well-mixed seed for one (seed, epoch, ...) tuple."""
    return int(np.random.SeedSequence(list(parts)).generate_state(1)[0])


def _uniform(generator: torch.Generator, spread: float) -> float:
    """A number drawn uniformly from -spread..spread."""
    return (torch.rand((), generator=generator).item() * 2.0 - 1.0) * spread


_LUMA = torch.tensor([0.299, 0.587, 0.114])
_RGB_TO_YIQ = torch.tensor([[0.299, 0.587, 0.114], [0.596, -0.274, -0.322], [0.211, -0.523, 0.312]])


def jitter_colours(rgb: torch.Tensor, generator: torch.Generator, config: AugmentationConfig) -> torch.Tensor:
    """Brightness, contrast, saturation and a hue turn (a rotation about YIQ's luma axis) of a
    (3, H, W) image in 0..1."""
    brightness = 1.0 + _uniform(generator, config.brightness)
    contrast = 1.0 + _uniform(generator, config.contrast)
    saturation = 1.0 + _uniform(generator, config.saturation)
    angle = _uniform(generator, config.hue) * 2.0 * math.pi
    rgb = rgb * brightness
    mean_grey = torch.einsum("c,chw->", _LUMA, rgb) / rgb[0].numel()
    rgb = (rgb - mean_grey) * contrast + mean_grey
    grey = torch.einsum("c,chw->hw", _LUMA, rgb)
    rgb = grey + (rgb - grey) * saturation
    rotation = torch.tensor([[1.0, 0.0, 0.0], [0.0, math.cos(angle), -math.sin(angle)],
                             [0.0, math.sin(angle), math.cos(angle)]])
    turn = torch.linalg.inv(_RGB_TO_YIQ) @ rotation @ _RGB_TO_YIQ
    return torch.einsum("dc,chw->dhw", turn, rgb).clamp(0.0, 1.0)


class TrainingFrames(Dataset):
    """A frame dataset's items, augmented as a function of (seed, epoch, index) alone, with the
    instance head's targets. Indexed by (epoch, index)."""

    def __init__(self, frames: Dataset, augmentation: AugmentationConfig, centre_sigma: float, seed: int,
                 rgb_key: str = "rgb"):
        self.frames, self.augmentation, self.centre_sigma, self.seed = frames, augmentation, centre_sigma, seed
        self.rgb_key = rgb_key  # the image the network reads: "rgb", or "rgb_hires" (network.label_rgb_key)

    def __len__(self) -> int:
        return len(self.frames)

    def __getitem__(self, key: tuple[int, int]) -> dict[str, torch.Tensor]:
        epoch, index = key
        item = self.frames[index]
        generator = torch.Generator().manual_seed(_seed_of(self.seed, epoch, index))
        images = {name: item[name] for name in (self.rgb_key, "depth", "classes", "instances")}
        if torch.rand((), generator=generator).item() < self.augmentation.flip_probability:
            images = {name: image.flip(-1) for name, image in images.items()}
        centre, offsets, offset_mask = instance_targets(images["classes"], images["instances"], self.centre_sigma)
        return {self.rgb_key: jitter_colours(images[self.rgb_key], generator, self.augmentation), "pose": item["pose"],
                "depth": images["depth"], "classes": images["classes"], "centre": centre, "offsets": offsets,
                "offset_mask": offset_mask}


def predict(network: PerceptionNetwork, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """The network's outputs for a batch of frames taken by the simulator's camera (its
    intrinsics at the size of the image the network reads, their horizons from the pose)."""
    rgb = batch[network.config.label_rgb_key]
    height, width = rgb.shape[-2:]
    floor = floor_inverse_depth(batch["pose"][:, 3], intrinsics(width, height), height, width)
    return network(rgb, floor)


def epoch_batches(frames: int, batch_size: int, seed: int, epoch: int) -> list[list[tuple[int, int]]]:
    """One epoch's batches of (epoch, index) keys, in the epoch's shuffled order."""
    order = torch.randperm(frames, generator=torch.Generator().manual_seed(_seed_of(seed, epoch))).tolist()
    return [[(epoch, index) for index in order[start:start + batch_size]] for start in range(0, frames, batch_size)]


def class_weights(frames: Dataset, config: PerceptionTrainingConfig) -> torch.Tensor:
    """Median-frequency balancing, softened by `class_weight_power`: small objects cover few
    pixels, and plain cross entropy would learn to call them background."""
    count = min(config.class_weight_frames, len(frames))
    indices = np.unique(np.linspace(0, len(frames) - 1, count).round().astype(int))
    counts = torch.zeros(config.network.classes, dtype=torch.float64)
    for index in indices:
        counts += torch.bincount(frames[int(index)]["classes"].reshape(-1), minlength=config.network.classes)
    frequency = counts / counts.sum()
    present = frequency > 0
    balanced = (frequency[present].median() / frequency.clamp(min=1e-12)) ** config.class_weight_power
    weights = torch.where(present, balanced, torch.tensor(config.max_class_weight, dtype=torch.float64))
    return weights.clamp(max=config.max_class_weight).float()


def perception_losses(outputs: dict[str, torch.Tensor], batch: dict[str, torch.Tensor], weights: torch.Tensor,
                      config: PerceptionTrainingConfig) -> dict[str, torch.Tensor]:
    class_loss = F.cross_entropy(outputs["class_logits"], batch["classes"], weight=weights)
    centre_loss = F.mse_loss(outputs["centre"], batch["centre"])
    mask = batch["offset_mask"]
    offset_loss = ((outputs["offsets"] - batch["offsets"]).abs() * mask).sum() / mask.sum().clamp(min=1.0)
    depth = batch["depth"]
    valid = torch.isfinite(depth) & (depth > 0)
    error = torch.where(valid, outputs["log_depth"] - torch.log(torch.where(valid, depth, 1.0)), 0.0)
    pixels = valid.sum(dim=(1, 2, 3)).clamp(min=1)
    mean_error = error.sum(dim=(1, 2, 3)) / pixels
    variance = (error ** 2).sum(dim=(1, 2, 3)) / pixels - mean_error ** 2
    depth_loss = error.abs().sum() / pixels.sum() + config.depth_scale_invariant_weight * variance.mean()
    loss = (class_loss + config.centre_loss_weight * centre_loss + config.offset_loss_weight * offset_loss
            + config.depth_loss_weight * depth_loss)
    return {"loss": loss, "class_loss": class_loss, "centre_loss": centre_loss, "offset_loss": offset_loss,
            "depth_loss": depth_loss}


def evaluate(network: PerceptionNetwork, frames: Dataset, batch_size: int, loader_workers: int,
             class_names: Sequence[str]) -> dict[str, Any]:
    """Pixel metrics on `frames`: mean IoU over the classes present (in truth or prediction),
    per-class recall (keyed by `class_names`, the network's classes), and depth abs-rel, RMSE and
    delta<1.25 over pixels with a true depth."""
    classes = network.config.classes
    confusion = torch.zeros(classes * classes, dtype=torch.int64)
    absolute_relative = squared = within = pixels = 0.0
    was_training = network.training
    network.eval()
    with torch.inference_mode():
        for batch in DataLoader(frames, batch_size=batch_size, num_workers=loader_workers):
            outputs = predict(network, batch)
            predicted = outputs["class_logits"].argmax(dim=1)
            confusion += torch.bincount((batch["classes"] * classes + predicted).reshape(-1), minlength=classes ** 2)
            depth = batch["depth"]
            valid = torch.isfinite(depth) & (depth > 0)
            truth, estimate = depth[valid].double(), outputs["log_depth"][valid].double().exp()
            absolute_relative += ((estimate - truth).abs() / truth).sum().item()
            squared += ((estimate - truth) ** 2).sum().item()
            within += (torch.maximum(estimate / truth, truth / estimate) < 1.25).sum().item()
            pixels += valid.sum().item()
    network.train(was_training)
    confusion = confusion.reshape(classes, classes).double()
    hits, truths, predictions = confusion.diag(), confusion.sum(dim=1), confusion.sum(dim=0)
    union = truths + predictions - hits
    recall = {name: (hits[i] / truths[i]).item() if truths[i] > 0 else None for i, name in enumerate(class_names)}
    present = [value for value in recall.values() if value is not None]
    return {
        "val_mean_iou": (hits[union > 0] / union[union > 0]).mean().item(),
        "val_mean_recall": sum(present) / len(present),
        "val_depth_abs_rel": absolute_relative / max(pixels, 1),
        "val_depth_rmse": math.sqrt(squared / max(pixels, 1)),
        "val_depth_delta1": within / max(pixels, 1),
        **{f"val_recall_{name}": value for name, value in recall.items()},
    }


def _first_difference(saved: Any, current: Any, where: str) -> str | None:
    """The first key (dotted) whose value differs between two nested dicts, described."""
    if isinstance(saved, dict) and isinstance(current, dict):
        for key in sorted(set(saved) | set(current)):
            found = _first_difference(saved.get(key), current.get(key), f"{where}.{key}".lstrip("."))
            if found:
                return found
        return None
    return None if saved == current else f"{where}={saved!r} there, {current!r} now"


@dataclass(frozen=True)
class PerceptionTrainingResult:
    weights: Path  # the final weights file
    steps: int
    metrics: dict[str, Any]  # the last validation's
    vocabulary: Vocabulary  # whose classes the weights are for


def train_perception(config: PerceptionTrainingConfig, train_frames: Dataset, val_frames: Dataset,
                     run_dir: str | Path, logger: ExperimentLogger | None = None,
                     command: str = "", classes: Sequence[str] = IQUAD_CLASSES) -> PerceptionTrainingResult:
    """Train on `train_frames`, validate on `val_frames` every epoch, resume from `run_dir`'s
    checkpoint when it holds one, and write the final weights (recording `command`). Frames are dicts of `rgb`
    (3, H, W) in 0..1, `depth` (1, H, W) metres, `classes` and `instances` (H, W) int64 and
    `pose` (4,): x, z, rotation, horizon, as `FrameDataset` yields them; `classes` is their label
    list (a `FrameDataset`'s `manifest.classes`), which the network predicts."""
    config, vocabulary = config.for_classes(classes)
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    if len(train_frames) == 0 or len(val_frames) == 0:
        raise ConfigError(f"the dataset has {len(train_frames)} training and {len(val_frames)} validation frames: "
                          f"both splits need frames; make one with `{DATASET_COMMAND}`")
    # The frames' labels are at the outputs' size, output_scale times the camera's (the size the
    # weights are for): finer outputs train on a dataset rendered at that size.
    label_size, output_scale = list(train_frames[0]["rgb"].shape[-2:]), config.network.output_scale
    image_size = [side // output_scale for side in label_size]
    if any(side % (config.network.downsampling * output_scale) for side in label_size):
        raise ConfigError(f"{label_size[0]}x{label_size[1]} frames: the network needs sides that are multiples of "
                          f"{config.network.downsampling * output_scale} (2 ** its {len(config.network.stage_widths)} "
                          f"stages, times network.output_scale={output_scale})")
    scale, rgb_key = config.network.input_scale // output_scale, config.network.label_rgb_key
    if scale > 1:  # the finer image must be there, at the scale the network reads
        wanted = [side * scale for side in label_size]
        for split, frames in (("train", train_frames), ("val", val_frames)):
            held = list(frames[0][rgb_key].shape[-2:]) if rgb_key in frames[0] else None
            if held != wanted:
                what = f"{held[0]}x{held[1]} {rgb_key} images" if held else f"no {rgb_key} images"
                raise ConfigError(f"network.input_scale={config.network.input_scale} reads {wanted[0]}x{wanted[1]} "
                                  f"{rgb_key} images of {label_size[0]}x{label_size[1]} frames; the dataset's {split} "
                                  f"split holds {what}: make one with `{DATASET_COMMAND} mode.hires_rgb=true "
                                  f"simulator.hires_scale={scale}`")
    torch.set_num_threads(config.threads)
    torch.manual_seed(config.seed)
    network = PerceptionNetwork(config.network)
    optimizer = torch.optim.Adam(network.parameters(), lr=config.learning_rate, weight_decay=config.weight_decay)
    steps_per_epoch = math.ceil(len(train_frames) / config.batch_size)
    total_steps = config.epochs * steps_per_epoch
    final_fraction = config.final_learning_rate / config.learning_rate

    def learning_rate_factor(step: int) -> float:
        if step < config.warmup_steps:
            return (step + 1) / config.warmup_steps
        progress = (step - config.warmup_steps) / max(total_steps - config.warmup_steps, 1)
        return final_fraction + (1.0 - final_fraction) * 0.5 * (1.0 + math.cos(math.pi * min(progress, 1.0)))

    scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, learning_rate_factor)
    curves = CurveWriter(run_dir, curve_fields(classes), "step", logger)
    checkpoint_path = run_dir / TRAINING_CHECKPOINT
    step, wall_seconds, window, metrics = 0, 0.0, {name: 0.0 for name in (*LOSSES, "steps")}, {}
    # What a resumed run must share with the one that wrote the checkpoint.
    run = {"training": config.to_dict(), "frames": {"train": len(train_frames), "val": len(val_frames),
                                                    "image_size": image_size}}
    if checkpoint_path.is_file():
        how = f"delete {checkpoint_path} to start over, or train into another hydra.run.dir"
        saved = read_checkpoint(checkpoint_path, TRAINING_FORMAT, how, what="training checkpoint", weights_only=True)
        difference = _first_difference(saved["run"], run, where="")
        if difference:
            raise ConfigError(f"{checkpoint_path} is a run with other settings ({difference}): {how}")
        network.load_state_dict(saved["model"])
        optimizer.load_state_dict(saved["optimizer"])
        scheduler.load_state_dict(saved["scheduler"])
        torch.set_rng_state(saved["rng_state"])  # each epoch's DataLoader draws from it
        balance = saved["class_weights"]
        step, wall_seconds, window, metrics = saved["step"], saved["wall_seconds"], saved["window"], saved["metrics"]
        curves.keep_until(step)
    else:
        balance = class_weights(train_frames, config)
    frames = TrainingFrames(train_frames, config.augmentation, config.centre_sigma, config.seed, rgb_key)
    started = time.perf_counter() - wall_seconds
    progress = tqdm(total=total_steps, initial=step, disable=not config.progress, desc="perception", unit="step")
    network.train()
    for epoch in range(step // steps_per_epoch, config.epochs):
        batches = epoch_batches(len(train_frames), config.batch_size, config.seed, epoch)[step % steps_per_epoch:]
        for batch in DataLoader(frames, batch_sampler=batches, num_workers=config.loader_workers):
            losses = perception_losses(predict(network, batch), batch, balance, config)
            optimizer.zero_grad()
            losses["loss"].backward()
            torch.nn.utils.clip_grad_norm_(network.parameters(), config.gradient_clip)
            optimizer.step()
            scheduler.step()
            step += 1
            progress.update()
            for name in LOSSES:
                window[name] += losses[name].item()
            window["steps"] += 1
            row = {"step": step, "epoch": epoch + 1, "wall_seconds": round(time.perf_counter() - started, 1),
                   "learning_rate": scheduler.get_last_lr()[0]}
            if step % config.log_every == 0:
                curves.write({**row, **{name: window[name] / window["steps"] for name in LOSSES}})
                window = {name: 0.0 for name in window}
            end_of_epoch = step % steps_per_epoch == 0
            if end_of_epoch:
                metrics = evaluate(network, val_frames, config.batch_size, config.loader_workers, classes)
                curves.write({**row, **metrics})
                progress.set_postfix(miou=f"{metrics['val_mean_iou']:.3f}",
                                     abs_rel=f"{metrics['val_depth_abs_rel']:.3f}")
            if end_of_epoch or step % config.checkpoint_every == 0:
                save_checkpoint(checkpoint_path, checkpoint_format=TRAINING_FORMAT, contents={
                    "run": run, "model": network.state_dict(), "optimizer": optimizer.state_dict(),
                    "scheduler": scheduler.state_dict(), "rng_state": torch.get_rng_state(), "step": step,
                    "class_weights": balance, "wall_seconds": time.perf_counter() - started, "window": window,
                    "metrics": metrics,
                })
    progress.close()
    weights_path = run_dir / WEIGHTS_NAME
    save_checkpoint(weights_path, checkpoint_format=WEIGHTS_FORMAT, contents={
        "state_dict": network.state_dict(), "network": config.network.to_dict(), "classes": list(classes),
        "vocabulary": vocabulary.name, "image_size": image_size, "command": command, "training": config.to_dict(),
        "steps": step, "train_frames": len(train_frames), "val_frames": len(val_frames), "metrics": metrics,
    })
    return PerceptionTrainingResult(weights_path, step, metrics, vocabulary)


def dataset_splits(root: str, image_size: Sequence[int]) -> tuple[Dataset, Dataset]:
    """The train and val splits of a dataset folder of `image_size` (height, width) frames;
    the dataset's own one-line ConfigError when the folder is missing, incomplete or other."""
    from hiprl.perception.dataset import FrameDataset  # only a real run reads a dataset folder

    return FrameDataset(root, "train", image_size), FrameDataset(root, "val", image_size)
