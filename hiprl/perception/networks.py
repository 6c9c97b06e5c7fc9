"""Compact perception networks: per-pixel classes, instances and metric depth from one RGB image and the camera's pitch.

The input is the image and one channel of camera geometry: for each pixel,
the inverse of the depth at which its ray would meet the floor
(`floor_inverse_depth`), which the camera's pitch (the pose's horizon) and
its fixed height decide. That is what the pose says about depth; with it
the network reads metric scale from geometry instead of guessing it from a
room's look, which differs between rooms.

One residual encoder (strided stages of residual blocks) feeds two decoders:
- segmentation: per-pixel logits over a vocabulary's labels (`IQUAD_CLASSES`
  for the kitchens; hiprl.perception.labels), an instance-centre
  heatmap and per-pixel offsets to the centre of the pixel's instance
  (Panoptic-DeepLab's instance head);
- depth: log-depth in metres, from up-projection blocks in the spirit of
  FCRN (Laina et al. 2016), so the metric scale is learned from the training
  rooms and needs no fitted correction afterwards.

Both decoders climb from the coarsest stage to half resolution with
up-projection blocks (upsample, two 3x3 convolutions, a projected shortcut,
and the encoder's features at that level added in), then a light
full-resolution head mixes in the stem's features, so that a small object of
a few pixels keeps sharp edges without paying for 3x3 convolutions at full
resolution. Reading a finer image than the camera's (`input_scale`, the
simulator's `rgb_hires`), the network can predict at its size too
(`output_scale`): the head then gives each camera pixel's sub-pixels, so the
trunk's work stays that of the camera's size.

Why centres and offsets for instances: a kitchen's cabinets and drawers are
one class, touch each other and are often coplanar, so connected components
of a class, even split at depth edges, merge a row of doors into one object;
per-pixel embeddings need a clustering step whose result depends on its
seeds and is slower. Voting for centres needs one forward pass and a
nearest-centre assignment: cheap, deterministic, and its targets follow from
the instance masks alone (`instance_targets`, the inverse of
`extract_instances`).
"""

from __future__ import annotations

import copy
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F
from torch.nn.utils.fusion import fuse_conv_bn_eval

from hiprl.errors import ConfigError
from hiprl.ontology import IQUAD_CLASSES
from hiprl.perception.geometry import Intrinsics
from hiprl.sim.types import CAMERA_HEIGHT


@dataclass(frozen=True)
class PerceptionNetworkConfig:
    # Per-pixel classes, background (index 0) included. None only in training settings: the
    # training dataset's class list decides it (hiprl.perception.training).
    classes: int | None = len(IQUAD_CLASSES)
    stem_width: int = 16  # channels of the full-resolution stem
    stage_widths: tuple[int, ...] = (32, 48, 96, 128)  # encoder stages, each halving the resolution
    stage_blocks: tuple[int, ...] = (1, 2, 2, 2)  # residual blocks per stage
    decoder_widths: tuple[int, ...] = (64, 48, 32)  # up-projections, coarsest first; the last at 1/2 resolution
    # 3x3 residual blocks at full resolution in the segmentation decoder's head, before its
    # outputs: they see the one-pixel seams between touching doors that the half-resolution
    # decoder blurs (0: the head is 1x1 convolutions only).
    segmentation_head_blocks: int = 0
    # The RGB image is this many times the camera's size (a power of two): the stem reads it at
    # its own resolution and strided convolutions bring it to the camera's, so thin objects and
    # door seams that the camera's image blurs away still reach the network (the simulator's
    # `rgb_hires`). 1: the image is the camera's.
    input_scale: int = 1
    # With input_scale > 1: the stem reads each input_scale x input_scale block of the image as
    # channels of one camera-sized image (a pixel unshuffle) and runs its one 3x3 convolution
    # there, instead of a 3x3 convolution at the image's size and strided ones down to the
    # camera's; nothing then works at the finer size, which halves a training step at 2x.
    space_to_depth: bool = False
    # The outputs are this many times the camera's size (a power of two, at most input_scale),
    # as sub-pixels: each decoder's head predicts output_scale ** 2 values a camera pixel, one
    # for each finer pixel within it (a pixel shuffle), so a fork two pixels wide in rgb_hires
    # can be two pixels wide in its mask. 1: masks and depth at the camera's size.
    output_scale: int = 1
    initial_depth: float = 2.0  # metres: the depth output starts here (a typical distance in a kitchen)
    offset_unit: float = 8.0  # pixels per unit of the raw offset output: targets span tens of pixels

    def __post_init__(self) -> None:
        widths = {"stem_width": [self.stem_width], "stage_widths": self.stage_widths,
                  "stage_blocks": self.stage_blocks, "decoder_widths": self.decoder_widths}
        for name, values in widths.items():
            if not values or any(not isinstance(v, int) or v < 1 for v in values):
                raise ConfigError(f"network.{name}={list(values)}: expected positive integers")
        if not isinstance(self.segmentation_head_blocks, int) or self.segmentation_head_blocks < 0:
            raise ConfigError(f"network.segmentation_head_blocks={self.segmentation_head_blocks!r}: "
                              "expected a whole number, 0 or more")
        for name in ("input_scale", "output_scale"):
            scale = getattr(self, name)
            if isinstance(scale, bool) or not isinstance(scale, int) or scale < 1 or scale & (scale - 1):
                raise ConfigError(f"network.{name}={scale!r}: expected a power of two (1, 2, 4, ...)")
        if self.output_scale > self.input_scale:
            raise ConfigError(f"network.output_scale={self.output_scale}: outputs cannot be finer than the image "
                              f"read (network.input_scale={self.input_scale})")
        if not isinstance(self.space_to_depth, bool):
            raise ConfigError(f"network.space_to_depth={self.space_to_depth!r}: expected true or false")
        if self.space_to_depth and self.input_scale == 1:
            raise ConfigError("network.space_to_depth=true: there are no blocks to read as channels at "
                              "network.input_scale=1")
        if self.classes is not None and (not isinstance(self.classes, int) or self.classes < 2):
            raise ConfigError(f"network.classes={self.classes!r}: needs background and at least one class")
        if len(self.stage_blocks) != len(self.stage_widths):
            raise ConfigError(f"network.stage_blocks has {len(self.stage_blocks)} entries, "
                              f"stage_widths {len(self.stage_widths)}: one each per stage")
        if len(self.decoder_widths) != len(self.stage_widths) - 1:
            raise ConfigError(f"network.decoder_widths needs {len(self.stage_widths) - 1} entries "
                              f"(one per stage after the first), got {len(self.decoder_widths)}")
        for name in ("initial_depth", "offset_unit"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"network.{name}={getattr(self, name)}: must be positive")

    @property
    def downsampling(self) -> int:
        """The camera's sides (the input's divided by `input_scale`) must be multiples of this."""
        return 2 ** len(self.stage_widths)

    @property
    def rgb_modality(self) -> str:
        """The simulator modality whose image the network reads."""
        return "rgb" if self.input_scale == 1 else "rgb_hires"

    @property
    def label_rgb_key(self) -> str:
        """The image the network reads in a dataset whose labels are at the outputs' size: its
        `rgb`, or its `rgb_hires` where the image is finer than the outputs."""
        return "rgb" if self.input_scale == self.output_scale else "rgb_hires"

    def to_dict(self) -> dict[str, Any]:
        return {key: list(value) if isinstance(value, tuple) else value for key, value in asdict(self).items()}

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> PerceptionNetworkConfig:
        return cls(**{key: tuple(value) if isinstance(value, list) else value for key, value in values.items()})


def _conv_bn(in_channels: int, out_channels: int, kernel: int, stride: int = 1) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(in_channels, out_channels, kernel, stride, kernel // 2, bias=False),
                         nn.BatchNorm2d(out_channels))


class ResidualBlock(nn.Module):
    """Two 3x3 convolutions and a shortcut (projected when the stride or width changes)."""

    def __init__(self, in_channels: int, out_channels: int, stride: int = 1):
        super().__init__()
        self.first = _conv_bn(in_channels, out_channels, 3, stride)
        self.second = _conv_bn(out_channels, out_channels, 3)
        self.shortcut = (nn.Identity() if stride == 1 and in_channels == out_channels
                         else _conv_bn(in_channels, out_channels, 1, stride))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return F.relu(self.second(F.relu(self.first(x))) + self.shortcut(x))


class UpProjection(nn.Module):
    """FCRN's up-projection, with the encoder's features at the new resolution added in.

    The 1x1 shortcut runs before the upsampling: a 1x1 convolution (and batch
    norm) commutes with nearest-neighbour upsampling, at a quarter of the cost.
    """

    def __init__(self, in_channels: int, skip_channels: int, out_channels: int):
        super().__init__()
        self.first = _conv_bn(in_channels, out_channels, 3)
        self.second = _conv_bn(out_channels, out_channels, 3)
        self.shortcut = _conv_bn(in_channels, out_channels, 1)
        self.skip = _conv_bn(skip_channels, out_channels, 1)

    def forward(self, x: torch.Tensor, skip: torch.Tensor) -> torch.Tensor:
        up = F.interpolate(x, scale_factor=2, mode="nearest")
        shortcut = F.interpolate(self.shortcut(x), scale_factor=2, mode="nearest")
        return F.relu(self.second(F.relu(self.first(up))) + shortcut + self.skip(skip))


class FullResolutionHead(nn.Module):
    """Half-resolution decoder features upsampled and mixed with the stem's, then `blocks` 3x3
    residual blocks at full resolution (none by default) and a 1x1 convolution to the outputs.

    Both projections are 1x1, so the decoder's runs before the (linear,
    per-channel) bilinear upsampling: without blocks the head costs two 1x1
    convolutions at full resolution.
    """

    def __init__(self, in_channels: int, stem_channels: int, outputs: int, blocks: int = 0):
        super().__init__()
        self.decoder = _conv_bn(in_channels, stem_channels, 1)
        self.stem = _conv_bn(stem_channels, stem_channels, 1)
        self.blocks = nn.Sequential(*(ResidualBlock(stem_channels, stem_channels) for _ in range(blocks)))
        self.out = nn.Conv2d(stem_channels, outputs, 1)

    def forward(self, x: torch.Tensor, stem: torch.Tensor) -> torch.Tensor:
        decoded = F.interpolate(self.decoder(x), size=stem.shape[-2:], mode="bilinear", align_corners=False)
        return self.out(self.blocks(F.relu(decoded + self.stem(stem))))


class Decoder(nn.Module):
    def __init__(self, config: PerceptionNetworkConfig, outputs: int, head_blocks: int = 0):
        super().__init__()
        widths = (config.stage_widths[-1],) + config.decoder_widths
        skips = config.stage_widths[-2::-1]
        self.ups = nn.ModuleList(UpProjection(widths[i], skips[i], widths[i + 1]) for i in range(len(skips)))
        self.sub_pixels = config.output_scale
        self.head = FullResolutionHead(widths[-1], config.stem_width, outputs * self.sub_pixels ** 2, head_blocks)

    def forward(self, features: list[torch.Tensor]) -> torch.Tensor:
        """`features`: the stem's, then each stage's, finest first."""
        x = features[-1]
        for up, skip in zip(self.ups, features[-2:0:-1], strict=True):
            x = up(x, skip)
        return F.pixel_shuffle(self.head(x, features[0]), self.sub_pixels)


def floor_inverse_depth(horizons: torch.Tensor, intrinsics: Intrinsics, height: int, width: int) -> torch.Tensor:
    """(N, 1, H, W): per pixel, 1 / the z-depth (metres) at which its ray meets the floor, 0 where
    it never does, for cameras at CAMERA_HEIGHT pitched down by `horizons` (N,) degrees.

    A ray through a pixel climbs `-(row + 0.5 - cy) / fy` per metre of z-depth in the camera's
    frame; pitched down by p, it drops `sin p + (row + 0.5 - cy) / fy * cos p` in the world.
    """
    _, fy, _, cy = intrinsics
    pitch = torch.deg2rad(horizons.float())[:, None]
    rows = (torch.arange(height, dtype=torch.float32) + 0.5 - cy) / fy
    drop = torch.sin(pitch) + rows[None] * torch.cos(pitch)
    return (drop.clamp(min=0.0) / CAMERA_HEIGHT)[:, None, :, None].expand(-1, 1, height, width)


class PerceptionNetwork(nn.Module):
    """RGB (N, 3, sH, sW) in 0..1 and `floor_inverse_depth` (N, 1, sH, sW), s the config's
    `input_scale` and (H, W) the camera's size, to `class_logits` (N, C, oH, oW), `centre`
    (N, 1, oH, oW) heatmap, `offsets` (N, 2, oH, oW) in output pixels (row, column) to the
    pixel's instance centre, and `log_depth` (N, 1, oH, oW), natural log of z-depth in
    metres; o is the config's `output_scale`."""

    def __init__(self, config: PerceptionNetworkConfig):
        super().__init__()
        if config.classes is None:
            raise ConfigError("network.classes is unset: a network needs its number of classes")
        self.config = config
        # One 3x3 convolution at the input's resolution, then one strided 3x3 per halving
        # down to the camera's (none at input_scale 1: the stem of the first weights); or, with
        # space_to_depth, the image's blocks as channels and one 3x3 convolution at the camera's.
        halvings = config.input_scale.bit_length() - 1
        if config.space_to_depth:
            self.stem = nn.Sequential(nn.PixelUnshuffle(config.input_scale),
                                      _conv_bn(4 * config.input_scale ** 2, config.stem_width, 3), nn.ReLU())
        else:
            self.stem = nn.Sequential(_conv_bn(4, config.stem_width, 3), nn.ReLU(), *(
                layer for _ in range(halvings)
                for layer in (_conv_bn(config.stem_width, config.stem_width, 3, 2), nn.ReLU())))
        stages, width = [], config.stem_width
        for stage_width, blocks in zip(config.stage_widths, config.stage_blocks, strict=True):
            stages.append(nn.Sequential(ResidualBlock(width, stage_width, stride=2),
                                        *(ResidualBlock(stage_width, stage_width) for _ in range(blocks - 1))))
            width = stage_width
        self.stages = nn.ModuleList(stages)
        self.segmentation = Decoder(config, config.classes + 3, config.segmentation_head_blocks)
        self.depth = Decoder(config, 1)
        nn.init.zeros_(self.depth.head.out.weight)
        nn.init.constant_(self.depth.head.out.bias, float(np.log(config.initial_depth)))

    def forward(self, rgb: torch.Tensor, floor: torch.Tensor) -> dict[str, torch.Tensor]:
        features = [self.stem(torch.cat([(rgb - 0.5) * 4.0, floor], dim=1))]  # roughly zero-mean, unit-scale input
        for stage in self.stages:
            features.append(stage(features[-1]))
        segmentation = self.segmentation(features)
        classes = self.config.classes
        return {
            "class_logits": segmentation[:, :classes],
            "centre": segmentation[:, classes:classes + 1],
            "offsets": segmentation[:, classes + 1:] * self.config.offset_unit,
            "log_depth": self.depth(features),
        }


def fused_for_inference(network: PerceptionNetwork) -> PerceptionNetwork:
    """A copy in eval mode with each batch norm folded into its convolution and channels-last
    memory: the same outputs (up to rounding) in fewer, faster operations on a CPU.
    Feed it channels-last input (`Tensor.contiguous(memory_format=torch.channels_last)`)."""
    fused = copy.deepcopy(network).eval()
    for module in list(fused.modules()):
        for name, child in module.named_children():
            if (isinstance(child, nn.Sequential) and len(child) == 2 and isinstance(child[0], nn.Conv2d)
                    and isinstance(child[1], nn.BatchNorm2d)):
                setattr(module, name, fuse_conv_bn_eval(child[0], child[1]))
    return fused.to(memory_format=torch.channels_last)


def instance_targets(classes: torch.Tensor, instances: torch.Tensor,
                     sigma: float) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Training targets of the instance head for one frame ((H, W) class and instance maps).

    Returns the centre heatmap (1, H, W): a Gaussian of `sigma` pixels around
    each object's centre of mass, the maximum where they overlap; the offsets
    (2, H, W): from each object pixel to its object's centre (rows, columns);
    and the object-pixel mask (1, H, W) where offsets are defined. Instance
    pixels of class 0 (background) are no object.
    """
    height, width = classes.shape
    rows, cols = torch.meshgrid(torch.arange(height, dtype=torch.float32),
                                torch.arange(width, dtype=torch.float32), indexing="ij")
    labels = torch.where(classes > 0, instances, torch.zeros_like(instances)).reshape(-1)
    objects = labels > 0
    heatmap = torch.zeros(1, height, width)
    offsets = torch.zeros(2, height * width)
    if objects.any():
        _, which = torch.unique(labels[objects], return_inverse=True)
        count = torch.bincount(which).float()
        centre_rows = torch.bincount(which, weights=rows.reshape(-1)[objects]).float() / count
        centre_cols = torch.bincount(which, weights=cols.reshape(-1)[objects]).float() / count
        offsets[0, objects] = centre_rows[which] - rows.reshape(-1)[objects]
        offsets[1, objects] = centre_cols[which] - cols.reshape(-1)[objects]
        squared = (rows[None] - centre_rows[:, None, None]) ** 2 + (cols[None] - centre_cols[:, None, None]) ** 2
        heatmap = torch.exp(-squared / (2 * sigma ** 2)).amax(dim=0, keepdim=True)
    return heatmap, offsets.reshape(2, height, width), objects.reshape(1, height, width).float()


@dataclass(frozen=True)
class Instance:
    object_class: int  # index into the class list
    mask: np.ndarray  # (H, W) bool
    score: float  # centre confidence x mean class probability over the mask, in 0..1


def extract_instances(outputs: dict[str, torch.Tensor], centre_threshold: float = 0.1, centre_kernel: int = 3,
                      max_centres: int = 32, min_pixels: int = 4) -> list[list[Instance]]:
    """Each frame's instances from the network's outputs (Panoptic-DeepLab's grouping).

    Centres are the heatmap's local maxima (within `centre_kernel` pixels)
    above `centre_threshold`, the `max_centres` strongest kept. Each pixel
    whose class is not background votes, through its offset, for the
    nearest centre; an instance is the pixels of one class that voted for one
    centre, so two touching objects of a class split at their centres, and a
    small object whose own centre was missed still stands apart from the
    receptacle around it. Instances under `min_pixels` pixels are dropped.
    Ties break by pixel order: the result is a function of the outputs alone.
    """
    heatmaps = outputs["centre"].detach().float()
    peaks = heatmaps == F.max_pool2d(heatmaps, centre_kernel, stride=1, padding=centre_kernel // 2)
    probabilities = torch.softmax(outputs["class_logits"].detach().float(), dim=1).numpy()
    offsets_all = outputs["offsets"].detach().float().numpy()
    frames = []
    for frame in range(heatmaps.shape[0]):
        heat = heatmaps[frame, 0].numpy()
        height, width = heat.shape
        flat_heat = heat.reshape(-1)
        candidates = np.flatnonzero(peaks[frame, 0].numpy().reshape(-1) & (flat_heat > centre_threshold))
        centres = candidates[np.argsort(-flat_heat[candidates], kind="stable")][:max_centres]
        classes = probabilities[frame].argmax(axis=0).reshape(-1)
        pixels = np.flatnonzero(classes > 0)
        if len(centres) == 0 or len(pixels) == 0:
            frames.append([])
            continue
        votes = np.stack([pixels // width, pixels % width], axis=1) + offsets_all[frame].reshape(2, -1)[:, pixels].T
        centre_points = np.stack([centres // width, centres % width], axis=1)
        nearest = ((votes[:, None, :] - centre_points[None]) ** 2).sum(axis=2).argmin(axis=1)
        groups = nearest * probabilities.shape[1] + classes[pixels]
        keys, group_of_pixel, counts = np.unique(groups, return_inverse=True, return_counts=True)
        own_probability = probabilities[frame].reshape(probabilities.shape[1], -1)[classes[pixels], pixels]
        mean_probability = np.bincount(group_of_pixel, weights=own_probability) / counts
        labels = np.full(height * width, -1)
        labels[pixels] = group_of_pixel
        labels = labels.reshape(height, width)
        instances = []
        for group in np.flatnonzero(counts >= min_pixels):
            centre, object_class = divmod(int(keys[group]), probabilities.shape[1])
            confidence = float(np.clip(flat_heat[centres[centre]], 0.0, 1.0))
            instances.append(Instance(object_class, labels == group, confidence * float(mean_probability[group])))
        instances.sort(key=lambda instance: -instance.score)
        frames.append(instances)
    return frames
