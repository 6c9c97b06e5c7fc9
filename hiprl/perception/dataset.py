"""`mode=dataset`: perception frames rendered from the simulator's scenes, for the learned detector and depth networks.

    python -m hiprl mode=dataset mode.out=outputs/perception_data                        # the kitchens, IQUAD's classes
    python -m hiprl mode=dataset simulator=house mode.out=outputs/perception_data_eqa    # the houses, EQA's classes

The simulator decides the scenes: its vocabulary picks a scene family (hiprl.perception.scenes:
the kitchens, or the houses), which says what differs between them; everything below is the same
for both. "Room" in the options means one scene: a kitchen, or a whole house.

Splits (the family's split, the task splits' spawn-seed pools):
- `train`: the training scenes (kitchens FloorPlan6..30; the first `train_rooms` training
  houses), spawn seeds of the `train` task split;
- `val`: the same scenes, spawn seeds of the `seen` split, and poses the train frames never take
  (each scene's poses are partitioned, VAL_POSE_SHARE of them held out);
- `test`: the unseen scenes (FloorPlan1..5; house-unseen-0..67), spawn seeds of the `unseen` split.

Train frames show each room in `looks_per_room` looks (`hiprl.sim.appearance.room_appearance`:
look 0 is the room's own, the others are drawn from the same material and light families), in
equal consecutive blocks: 25 rooms' layouts in 25 x looks_per_room kitchens' materials, so that a
network cannot learn a room's cabinets by their colour. Val and test frames show every room in
its own look, the one episodes see. A house has one look.

Each frame is a pure function of (seed, split, scene, frame index), drawn before anything
renders, so any shard can be rendered alone: a spawn seed (objects placed as that episode places
them), a pose an agent takes (a reachable cell, any of the four rotations and four horizons, or,
for the family's `looking_share` of the frames, one of its poses that look at a thing: a
receptacle's opening pose from the layout, where the agent looks into it, or a pose that sees one
of a house's objects) and, for its `open_share` of the frames, an openable receptacle in view and
in reach opened by AI2-THOR's rules before the frame is taken (at an opening pose, its own
receptacle).

On disk, under `out`:
- `<split>/shard-NNNNN.npz`, `shard_size` frames each (the last one of a split fewer), arrays
  over the shard's N frames: `rgb` (N, H, W, 3) uint8; `depth` (N, H, W) float16, metres along
  the optical axis; `classes` (N, H, W) uint8, an index into the manifest's `classes`, the labels
  of the simulator's vocabulary (hiprl.perception.labels: 0 is background, and anything outside
  the vocabulary); `instances` (N, H, W) int16, 1.. numbering the objects of the
  frame in the simulator's instance order (0: none; nonzero exactly where `classes` is);
  `rgb_hires` (N, sH, sW, 3) uint8 with `mode.hires_rgb` (s the simulator's hires_scale);
  `pose` (N, 4) float32, the agent's x, z (metres), rotation and horizon (degrees); `scene` (N,)
  str; `episode_seed` (N,) int64, the spawn seed; `opened` (N,) str, the id of the receptacle
  opened for the frame ("" if none). Frames run room by room in the split's room order.
- `manifest.json`: see `Manifest`. It is written before the first shard and after each one, and
  marked `complete` at the end, so a killed run leaves a manifest that says what is done.

Shards are byte-identical for the same options (zip members carry a fixed timestamp). A run on
a folder that holds a manifest made with the same options keeps every shard whose SHA-256 matches
the manifest's and renders the rest; other options are refused, naming the first difference.

Render speed at 64x64 with Mesa's software EGL (benchmarks/perception/README.md): kitchens about
66 frames/s; houses about 48 frames/s with both cores busy with an evaluation, most of it the
second or so each house's split spends finding its viewing poses, so the houses' default 32,020
frames take about 11 minutes.
"""

from __future__ import annotations

import bisect
import dataclasses
import functools
import hashlib
import io
import json
import os
import time
import zipfile
import zlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from hiprl.errors import ConfigError
from hiprl.ontology import Vocabulary
from hiprl.perception.labels import (
    VOCABULARIES,
    class_in_vocabulary,
    describe_labels,
    label_classes,
    vocabulary_of_labels,
)
from hiprl.perception.scenes import DATASET_COMMAND, KITCHENS, SceneFamily, family_of_simulator
from hiprl.sim.interface import Simulator
from hiprl.sim.types import GRID_SIZE, HORIZONS, ROTATION_STEP, Action, AgentPose
from hiprl.tasks.splits import SEED_POOL_SIZE, SPLITS

FORMAT_VERSION = 1
MANIFEST_NAME = "manifest.json"
SPLIT_NAMES: tuple[str, ...] = ("train", "val", "test")
#: Spawn seeds come from the task splits' disjoint pools, so val and test frames show the
#: arrangements the seen- and unseen-room evaluations use, never the training ones.
SPAWN_POOLS = {"train": SPLITS["train"], "val": SPLITS["seen"], "test": SPLITS["unseen"]}
VAL_POSE_SHARE = 0.2  # of each training room's poses, held out for val
ROTATIONS: tuple[int, ...] = tuple(range(0, 360, ROTATION_STEP))
MODALITIES: tuple[str, ...] = ("rgb", "depth", "segmentation")
_ZIP_TIMESTAMP = (1980, 1, 1, 0, 0, 0)  # the earliest a zip member can carry
_POSE_PARTITION_STREAM, _FRAME_STREAM = 0, 1


def _room_code(scene: str) -> int:
    return zlib.crc32(scene.encode())


# -- what to render ---------------------------------------------------------------------------


@dataclass(frozen=True)
class DatasetSpec:
    """Everything that decides a dataset's frames; `config()` is what the manifest records.
    The simulator's scene family (`scenes`) follows from its `_target_`."""

    simulator: dict  # the simulator's config node (`_target_` and options), built once per room
    seed: int
    frames_per_room: int  # train
    val_frames_per_room: int
    test_frames_per_room: int
    shard_size: int
    rooms: tuple[str, ...] | None = None  # only these rooms (each split keeps its own); None: all
    looks_per_room: int = 1  # train frames' looks of each room (1: its own only)
    train_rooms: int | None = None  # train and val: only the first this many training rooms; None: all
    hires_rgb: bool = False  # also store `rgb_hires`, the view at the simulator's hires_scale times its size
    scenes: SceneFamily = dataclasses.field(init=False, repr=False, compare=False)

    @classmethod
    def with_defaults(cls, simulator: dict, seed: int, **options: Any) -> DatasetSpec:
        """The spec of mode=dataset's options, those given as None taking the defaults of the
        simulator's scene family (`SceneFamily.defaults`: the kitchens' and the houses' differ)."""
        defaults = family_of_simulator(simulator).defaults
        return cls(simulator=simulator, seed=seed,
                   **{key: defaults.get(key) if value is None else value for key, value in options.items()})

    def __post_init__(self):
        # The simulator's default modalities do not change the frames (every frame asks for what it
        # stores), nor does its hires_scale when no rgb_hires is stored.
        unused = {"modalities"} | (set() if self.hires_rgb else {"hires_scale"})
        object.__setattr__(self, "simulator", {k: v for k, v in self.simulator.items() if k not in unused})
        if not isinstance(self.hires_rgb, bool):
            raise ConfigError(f"mode.hires_rgb={self.hires_rgb!r}: expected true or false")
        object.__setattr__(self, "scenes", family_of_simulator(self.simulator))
        if not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"seed={self.seed!r}: the dataset's seed must be a non-negative integer")
        for split in SPLIT_NAMES:
            count = self.per_room(split)
            if count < 0:
                raise ConfigError(f"mode.{self.count_key(split)}={count}: must be at least 0")
        if not any(self.per_room(split) for split in SPLIT_NAMES):
            raise ConfigError("mode.frames_per_room, mode.val_frames_per_room and mode.test_frames_per_room "
                              "are all 0: nothing to render")
        if self.shard_size < 1:
            raise ConfigError(f"mode.shard_size={self.shard_size}: must be at least 1")
        if not isinstance(self.looks_per_room, int) or self.looks_per_room < 1:
            raise ConfigError(f"mode.looks_per_room={self.looks_per_room!r}: must be at least 1")
        if self.looks_per_room > 1 and not self.scenes.dresses_looks:
            raise ConfigError(f"mode.looks_per_room={self.looks_per_room}: {self.scenes.name} have one look each: "
                              "set mode.looks_per_room=1")
        if self.train_rooms is not None:
            trainable = len(self.scenes.train_scenes)
            if isinstance(self.train_rooms, bool) or not isinstance(self.train_rooms, int) or not (
                    1 <= self.train_rooms <= trainable):
                raise ConfigError(f"mode.train_rooms={self.train_rooms!r}: must be in 1..{trainable}, the training "
                                  f"{self.scenes.name}")
        if self.rooms is not None:
            known = frozenset(self.scenes.scenes)
            unknown = [room for room in self.rooms if room not in known]
            if unknown:
                raise ConfigError(f"mode.rooms: unknown room {unknown[0]!r} ({self.scenes.naming})")
            object.__setattr__(self, "rooms", tuple(room for room in self.scenes.scenes if room in self.rooms))
        for split in SPLIT_NAMES:
            if self.per_room(split) and not self.split_rooms(split):
                candidates = self._candidate_rooms(split)
                raise ConfigError(f"mode.rooms={_override_value(self.rooms)} has no {split} room "
                                  f"({candidates[0]}..{candidates[-1]}): add one, or set "
                                  f"mode.{self.count_key(split)}=0")

    @staticmethod
    def count_key(split: str) -> str:
        return "frames_per_room" if split == "train" else f"{split}_frames_per_room"

    def per_room(self, split: str) -> int:
        return getattr(self, self.count_key(split))

    def _candidate_rooms(self, split: str) -> tuple[str, ...]:
        """The family's rooms of `split`, cut to `train_rooms` for train and val."""
        rooms = self.scenes.split_scenes(split)
        return rooms if split == "test" or self.train_rooms is None else rooms[:self.train_rooms]

    def split_rooms(self, split: str) -> tuple[str, ...]:
        return tuple(room for room in self._candidate_rooms(split) if self.rooms is None or room in self.rooms)

    def frames(self, split: str) -> int:
        return self.per_room(split) * len(self.split_rooms(split))

    def shards(self) -> list[Shard]:
        shards = []
        for split in SPLIT_NAMES:
            total = self.frames(split)
            for index, start in enumerate(range(0, total, self.shard_size)):
                shards.append(Shard(split, index, start, min(self.shard_size, total - start)))
        return shards

    def frame_plan(self, split: str, index: int) -> FramePlan:
        """Frame `index` of `split` (frames run room by room)."""
        per_room = self.per_room(split)
        room, k = divmod(index, per_room)
        look = k * self.looks_per_room // per_room if split == "train" else 0
        return plan_frame(self.seed, split, self.split_rooms(split)[room], k, look, self.scenes)

    def config(self) -> dict[str, Any]:
        """The options, keyed as the command line names them (`seed`, `simulator.width`, `mode.*`).
        `mode.train_rooms` and `mode.hires_rgb` are recorded only when set, so a manifest made
        before they existed reads the same."""
        mode = {self.count_key(split): self.per_room(split) for split in SPLIT_NAMES}
        mode["shard_size"] = self.shard_size
        mode["rooms"] = None if self.rooms is None else list(self.rooms)
        mode["looks_per_room"] = self.looks_per_room
        if self.train_rooms is not None:
            mode["train_rooms"] = self.train_rooms
        if self.hires_rgb:
            mode["hires_rgb"] = True
        return json.loads(json.dumps({"seed": self.seed, "simulator": self.simulator, "mode": mode}))

    def command(self, out: str | Path) -> str:
        """The command line that makes (or resumes) this dataset in `out` (the family's command
        names the simulator: `_target_` is no command-line option)."""
        options = [f"{key}={_override_value(value)}" for key, value in _flat(self.config()).items()
                   if not key.rpartition(".")[2].startswith("_")]
        return " ".join([self.scenes.dataset_command, f"mode.out={out}", *options])


@dataclass(frozen=True)
class Shard:
    split: str
    index: int
    start: int  # index of its first frame in the split
    frames: int

    @property
    def file(self) -> str:
        """Its path under the dataset folder."""
        return f"{self.split}/shard-{self.index:05d}.npz"


@dataclass(frozen=True)
class FramePlan:
    """What one frame shows, drawn before anything renders so that every frame stands alone."""

    scene: str
    episode_seed: int  # spawn seed: the objects are where that episode puts them
    pose: AgentPose
    opens: bool  # open a receptacle in view and in reach, if there is one
    receptacle: str | None  # the thing this pose looks at (SceneFamily.looking_poses): the one opened, when it can be
    choice: float  # in [0, 1): which of the receptacles in reach is opened otherwise
    look: int = 0  # the room's look (hiprl.sim.appearance.room_appearance; 0: its own)


def _pose_key(pose: AgentPose) -> tuple[tuple[int, int], int, int]:
    return pose.cell, int(pose.rotation) % 360, int(pose.horizon)


@functools.lru_cache(maxsize=128)
def split_poses(seed: int, split: str, scene: str, family: SceneFamily = KITCHENS) -> tuple[AgentPose, ...]:
    """The poses `split` takes in `scene` (of `family`): reachable cells x rotations x horizons;
    the training rooms' poses are partitioned between train and val (VAL_POSE_SHARE held out for val)."""
    poses = [AgentPose(cx * GRID_SIZE, cz * GRID_SIZE, rotation, horizon)
             for cx, cz in sorted(family.load_layout(scene).cells) for rotation in ROTATIONS for horizon in HORIZONS]
    if split == "test":
        return tuple(poses)
    held_out = np.random.default_rng([seed, _room_code(scene), _POSE_PARTITION_STREAM]).random(len(poses))
    return tuple(pose for pose, u in zip(poses, held_out) if (u < VAL_POSE_SHARE) == (split == "val"))


@functools.lru_cache(maxsize=128)
def _looking_poses(seed: int, split: str, scene: str, family: SceneFamily) -> tuple[tuple[str, AgentPose], ...]:
    """(thing's id, pose) of the family's poses that look at a thing and that `split` takes."""
    taken = {_pose_key(pose) for pose in split_poses(seed, split, scene, family)}
    return tuple((thing, pose) for thing, pose in family.looking_poses(family.load_layout(scene))
                 if _pose_key(pose) in taken)


def plan_frame(seed: int, split: str, scene: str, index: int, look: int = 0,
               family: SceneFamily = KITCHENS) -> FramePlan:
    """Frame `index` of `scene` (of `family`) in `split`, shown in `look`: a pure function of its
    arguments (the look changes only the materials and lights, never what the frame shows)."""
    pool = SPAWN_POOLS[split]
    rng = np.random.default_rng([seed, pool.code, _room_code(scene), _FRAME_STREAM, index])
    episode_seed = pool.seed_base + int(rng.integers(SEED_POOL_SIZE))
    looking = _looking_poses(seed, split, scene, family)
    receptacle = None
    if looking and rng.random() < family.looking_share:
        receptacle, pose = looking[int(rng.integers(len(looking)))]
    else:
        poses = split_poses(seed, split, scene, family)
        pose = poses[int(rng.integers(len(poses)))]
    return FramePlan(scene, episode_seed, pose, bool(rng.random() < family.open_share), receptacle,
                     float(rng.random()), look)


# -- rendering ----------------------------------------------------------------------------------


def label_maps(segmentation: np.ndarray, instance_ids: Sequence[str],
               vocabulary: Vocabulary) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel label (hiprl.perception.labels: an index into the vocabulary's label classes) and
    frame instance number (1.. in the simulator's instance order; 0 where the label is
    background) of a simulator segmentation."""
    index = {name: label for label, name in enumerate(label_classes(vocabulary))}
    class_of = np.array([index.get(class_in_vocabulary(i, vocabulary), 0) for i in instance_ids], dtype=np.uint8)
    classes = class_of[segmentation]
    shown = np.unique(segmentation[classes > 0])
    number = np.zeros(len(instance_ids), dtype=np.int16)
    number[shown] = np.arange(1, len(shown) + 1)
    return classes, number[segmentation]


def _open_in_reach(simulator: Simulator, plan: FramePlan) -> str:
    """Open the plan's receptacle, or one drawn among those in view and in reach; its id, or ""."""
    in_reach = [o.object_id for o in simulator.metadata().objects if o.openable and o.visible and not o.is_open]
    if not in_reach:
        return ""
    target = plan.receptacle if plan.receptacle in in_reach else in_reach[int(plan.choice * len(in_reach))]
    return target if simulator.step(Action("OpenObject", target), ()).success else ""


def render_frame(simulator: Simulator, plan: FramePlan, hires_rgb: bool = False) -> dict[str, Any]:
    """One frame's arrays, from a simulator of `plan.scene`, labelled in its vocabulary (with
    `rgb_hires` too when `hires_rgb`)."""
    simulator.reset(plan.episode_seed, plan.pose)
    opened = _open_in_reach(simulator, plan) if plan.opens else ""
    observation = simulator.observe(MODALITIES + (("rgb_hires",) if hires_rgb else ()))
    classes, instances = label_maps(observation.segmentation, observation.instance_ids, simulator.vocabulary)
    pose = plan.pose
    return {
        "rgb": observation.rgb,
        **({"rgb_hires": observation.rgb_hires} if hires_rgb else {}),
        "depth": observation.depth.astype(np.float16),
        "classes": classes,
        "instances": instances,
        "pose": np.array([pose.x, pose.z, pose.rotation, pose.horizon], dtype=np.float32),
        "scene": plan.scene,
        "episode_seed": np.int64(plan.episode_seed),
        "opened": opened,
    }


class _RoomSimulators:
    """One simulator at a time, for the room and look being rendered (frames run room by room,
    look by look)."""

    def __init__(self, make_simulator: Callable[..., Simulator]):
        self._make_simulator = make_simulator
        self.key: tuple[str, int] | None = None
        self.simulator: Simulator | None = None

    def get(self, scene: str, look: int = 0) -> Any:
        if (scene, look) != self.key:
            self.close()
            # look 0 is every simulator's default: only another look is asked for by name
            self.simulator = self._make_simulator(scene, look=look) if look else self._make_simulator(scene)
            self.key = (scene, look)
        return self.simulator

    def close(self) -> None:
        if self.simulator is not None:
            self.simulator.close()
        self.simulator = self.key = None


# -- storage ------------------------------------------------------------------------------------


@dataclass
class Manifest:
    """`manifest.json`: what the folder holds and the options that made it."""

    version: int
    classes: list[str]  # the labels of the simulator's vocabulary: index i of `classes` arrays is classes[i]
    image_size: list[int]  # [height, width]
    seed: int
    frames: dict[str, int]  # per split
    rooms: dict[str, list[str]]  # per split, in frame order
    shards: list[dict[str, Any]]  # {"split", "file" (under the folder), "frames", "sha256" (None: not written)}
    config: dict[str, Any]  # DatasetSpec.config(): the options that made it
    command: str  # the command line that makes or resumes it
    complete: bool = False  # every shard written
    hires_size: list[int] | None = None  # [height, width] of the `rgb_hires` arrays; None: the shards hold none

    def write(self, root: Path) -> None:
        _replace(root / MANIFEST_NAME, (json.dumps(dataclasses.asdict(self), indent=2) + "\n").encode())

    @classmethod
    def read(cls, root: Path) -> Manifest | None:
        """The folder's manifest, None if it has none; ConfigError if it cannot be read."""
        path = root / MANIFEST_NAME
        if not path.is_file():
            return None
        try:
            return cls(**json.loads(path.read_text()))
        except (ValueError, TypeError) as error:
            raise ConfigError(f"{path} is not a perception dataset manifest ({str(error).splitlines()[0]}): "
                              f"delete {root} and make it again with {DATASET_COMMAND} mode.out={root}") from None


def _replace(path: Path, data: bytes) -> None:
    """Write `path` whole or not at all: a killed run never leaves half a file under its name."""
    partial = path.with_name(path.name + ".partial")
    partial.write_bytes(data)
    os.replace(partial, path)


def _sha256(path: Path) -> str:
    with path.open("rb") as stream:
        return hashlib.file_digest(stream, "sha256").hexdigest()


def _npz_bytes(arrays: Mapping[str, np.ndarray]) -> bytes:
    """np.savez_compressed's format, with fixed member timestamps so that equal arrays give equal bytes."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, array in arrays.items():
            member = zipfile.ZipInfo(f"{name}.npy", date_time=_ZIP_TIMESTAMP)
            member.compress_type = zipfile.ZIP_DEFLATED
            with archive.open(member, "w", force_zip64=True) as stream:
                np.lib.format.write_array(stream, np.ascontiguousarray(array), allow_pickle=False)
    return buffer.getvalue()


def write_shard(path: Path, frames: Sequence[Mapping[str, Any]]) -> str:
    """Stack frames into one shard at `path`; returns its SHA-256."""
    arrays = {key: np.stack([np.asarray(frame[key]) for frame in frames]) for key in frames[0]}
    data = _npz_bytes(arrays)
    path.parent.mkdir(parents=True, exist_ok=True)
    _replace(path, data)
    return hashlib.sha256(data).hexdigest()


def _flat(mapping: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in mapping.items():
        if isinstance(value, Mapping):
            flat.update(_flat(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def _override_value(value: Any) -> str:
    """`value` as a Hydra command-line override writes it."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(_override_value(item) for item in value) + "]"
    return str(value)


def _check_resumable(root: Path, previous: Manifest, spec: DatasetSpec) -> None:
    """Refuse to add to a folder made with other options, naming the first difference."""
    fix = f"choose another mode.out, or delete {root} to make it again"
    if previous.version != FORMAT_VERSION or previous.classes != list(label_classes(spec.scenes.vocabulary)):
        raise ConfigError(f"{root} holds a dataset of format version {previous.version} with "
                          f"{len(previous.classes)} classes, not version {FORMAT_VERSION} with "
                          f"{describe_labels(spec.scenes.vocabulary)}: {fix}")
    old, new = _flat(previous.config), _flat(spec.config())
    for key in [*new, *(key for key in old if key not in new)]:
        if old.get(key, "<unset>") != new.get(key, "<unset>"):
            raise ConfigError(f"{root} holds a dataset made with {key}={_override_value(old.get(key))}, "
                              f"not {key}={_override_value(new.get(key))}: {fix}")


def _kept_shards(root: Path, previous: Manifest | None) -> dict[str, str]:
    """file -> SHA-256 of the shards already written whose bytes still match the manifest."""
    if previous is None:
        return {}
    return {entry["file"]: entry["sha256"] for entry in previous.shards
            if entry.get("sha256") and (root / entry["file"]).is_file()
            and _sha256(root / entry["file"]) == entry["sha256"]}


def _previous_manifest(root: Path, spec: DatasetSpec) -> Manifest | None:
    """The manifest of an earlier run of `spec` in `root` (None for a new folder); a folder that
    holds something else, or a dataset made with other options, is refused."""
    if root.exists() and not root.is_dir():
        raise ConfigError(f"mode.out={root} is a file, not a folder: choose another mode.out")
    previous = Manifest.read(root) if root.is_dir() else None
    if previous is None and root.is_dir() and any(root.iterdir()):
        raise ConfigError(f"mode.out={root} is a folder that holds other files and no {MANIFEST_NAME}: "
                          "choose another mode.out")
    if previous is not None:
        _check_resumable(root, previous, spec)
    return previous


def build_dataset(out: str | Path, spec: DatasetSpec, make_simulator: Callable[..., Simulator],
                  progress: bool = True) -> dict[str, Any]:
    """Render `spec` into `out` with simulators `make_simulator(scene)` builds (of `spec.simulator`'s
    options; `make_simulator(scene, look=k)` for another look), keeping the shards a previous run
    with the same options wrote; returns a summary (frames per split, frames rendered and kept,
    seconds, frames/s)."""
    root = Path(out)
    previous = _previous_manifest(root, spec)
    shards = spec.shards()
    total = sum(shard.frames for shard in shards)
    simulators = _RoomSimulators(make_simulator)
    started = time.perf_counter()
    rendered = 0
    try:
        first = simulators.get(spec.frame_plan(shards[0].split, 0).scene)  # a bad simulator option fails here
        manifest = Manifest(
            version=FORMAT_VERSION, classes=list(label_classes(spec.scenes.vocabulary)),
            image_size=[first.height, first.width],
            seed=spec.seed, frames={split: spec.frames(split) for split in SPLIT_NAMES},
            rooms={split: list(spec.split_rooms(split)) if spec.frames(split) else [] for split in SPLIT_NAMES},
            shards=[{"split": s.split, "file": s.file, "frames": s.frames, "sha256": None} for s in shards],
            config=spec.config(), command=spec.command(out),
            hires_size=[first.height * first.hires_scale, first.width * first.hires_scale] if spec.hires_rgb else None,
        )
        kept = _kept_shards(root, previous)
        for entry in manifest.shards:
            entry["sha256"] = kept.get(entry["file"])
        root.mkdir(parents=True, exist_ok=True)
        manifest.write(root)
        with tqdm(total=total, unit="frame", desc=f"dataset {root.name}", disable=not progress) as bar:
            bar.update(sum(s.frames for s in shards if s.file in kept))
            for shard, entry in zip(shards, manifest.shards):
                if shard.file in kept:
                    continue
                frames = []
                for index in range(shard.start, shard.start + shard.frames):
                    plan = spec.frame_plan(shard.split, index)
                    frames.append(render_frame(simulators.get(plan.scene, plan.look), plan, spec.hires_rgb))
                    bar.update()
                entry["sha256"] = write_shard(root / shard.file, frames)
                rendered += shard.frames
                manifest.write(root)
    finally:
        simulators.close()
    manifest.complete = True
    manifest.write(root)
    seconds = time.perf_counter() - started
    return {"out": str(root), "frames": manifest.frames, "rendered": rendered, "kept": total - rendered,
            "seconds": round(seconds, 1), "frames_per_second": round(rendered / seconds, 1) if rendered else None}


# -- reading ------------------------------------------------------------------------------------


def open_dataset(root: str | Path, image_size: Sequence[int] | None = None) -> Manifest:
    """The manifest of a complete dataset whose shards all match their checksums, labelled in a
    vocabulary's classes (hiprl.perception.labels) and made at `image_size`, (height, width), when
    given; otherwise a one-line ConfigError naming the problem and the command that fixes it."""
    root = Path(root)
    if not root.is_dir():
        raise ConfigError(f"no perception dataset at {root}: make it with {DATASET_COMMAND} mode.out={root}")
    manifest = Manifest.read(root)
    if manifest is None:
        raise ConfigError(f"{root} has no {MANIFEST_NAME}, so it is not a perception dataset: "
                          f"make one with {DATASET_COMMAND} mode.out={root}")
    remake = f"delete {root} and make it again with {manifest.command}"
    if manifest.version != FORMAT_VERSION:
        raise ConfigError(f"{root} has dataset format version {manifest.version}, this hiprl reads "
                          f"{FORMAT_VERSION}: {remake}")
    if vocabulary_of_labels(manifest.classes) is None:
        known = " or ".join(describe_labels(vocabulary) for vocabulary in VOCABULARIES.values())
        raise ConfigError(f"{root} was made for other classes ({len(manifest.classes)}, not {known}): {remake}")
    if image_size is not None and list(manifest.image_size) != list(image_size):
        (height, width), (made_height, made_width) = image_size, manifest.image_size
        raise ConfigError(f"{root} holds {made_height}x{made_width} frames, not {height}x{width}: make a "
                          f"dataset at that size in a new folder with {DATASET_COMMAND} mode.out=<new folder> "
                          f"simulator.height={height} simulator.width={width}")
    if not manifest.complete:
        raise ConfigError(f"{root} is incomplete (its run was stopped): finish it with {manifest.command}")
    for entry in manifest.shards:
        path = root / entry["file"]
        if not path.is_file():
            raise ConfigError(f"{root} is incomplete: shard {entry['file']} is missing; render it again "
                              f"with {manifest.command}")
        if _sha256(path) != entry["sha256"]:
            raise ConfigError(f"{root}: shard {entry['file']} does not match its checksum; render it again "
                              f"with {manifest.command}")
    return manifest


class FrameDataset(torch.utils.data.Dataset):
    """One split of a perception dataset, a dict of tensors per frame: `rgb` float [3, H, W] in 0..1
    (and `rgb_hires` float [3, sH, sW] when the dataset holds it, `manifest.hires_size`),
    `depth` float [1, H, W] metres, `classes` long [H, W] (indices into `manifest.classes`), `instances` long
    [H, W] (0: none), `pose` float [4] (x, z, rotation, horizon). `scenes` names each frame's room.

    The folder is validated on construction (open_dataset). A shard is decompressed the first
    time one of its frames is read and kept (about 30 KB a frame at 64 x 64).
    """

    def __init__(self, root: str | Path, split: str, image_size: Sequence[int] | None = None):
        manifest = open_dataset(root, image_size)
        if split not in manifest.frames:
            raise ConfigError(f"no split {split!r} in {root} (splits: {', '.join(manifest.frames)})")
        self.root, self.split, self.manifest = Path(root), split, manifest
        self._files = [entry["file"] for entry in manifest.shards if entry["split"] == split]
        counts = [entry["frames"] for entry in manifest.shards if entry["split"] == split]
        self._starts = np.cumsum([0, *counts]).tolist()
        self._loaded: dict[int, dict[str, np.ndarray]] = {}
        self._keys = ("rgb", "depth", "classes", "instances", "pose") + (("rgb_hires",) if manifest.hires_size else ())
        self.scenes: tuple[str, ...] = tuple(scene for name in self._files for scene in self._read(name, "scene"))

    def _read(self, file: str, key: str) -> np.ndarray:
        with np.load(self.root / file, allow_pickle=False) as arrays:
            return arrays[key]

    def _shard(self, shard: int) -> dict[str, np.ndarray]:
        if shard not in self._loaded:
            with np.load(self.root / self._files[shard], allow_pickle=False) as arrays:
                self._loaded[shard] = {key: arrays[key] for key in self._keys}
        return self._loaded[shard]

    def __len__(self) -> int:
        return self._starts[-1]

    def __getitem__(self, index: int) -> dict[str, torch.Tensor]:
        if not 0 <= index < len(self):
            raise IndexError(f"frame {index} of a {len(self)}-frame split")
        shard = bisect.bisect_right(self._starts, index) - 1
        arrays, i = self._shard(shard), index - self._starts[shard]
        images = {key: torch.from_numpy(arrays[key][i]).permute(2, 0, 1).float().div_(255)
                  for key in ("rgb", "rgb_hires") if key in arrays}
        return {
            **images,
            "depth": torch.from_numpy(arrays["depth"][i].astype(np.float32)).unsqueeze(0),
            "classes": torch.from_numpy(arrays["classes"][i].astype(np.int64)),
            "instances": torch.from_numpy(arrays["instances"][i].astype(np.int64)),
            "pose": torch.from_numpy(arrays["pose"][i].copy()),
        }
