"""The perception dataset: frames agree with the simulator, splits keep their rooms, runs are
seeded and resumable, and a bad folder or bad options fail in one line."""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.errors import ConfigError, HiprlError
from hiprl.ontology import IQUAD_CLASSES
from hiprl.perception import dataset
from hiprl.perception.dataset import (
    DatasetSpec,
    FrameDataset,
    FramePlan,
    open_dataset,
    plan_frame,
    render_frame,
    split_poses,
)
from hiprl.perception.detector import iquad_class_of_instance
from hiprl.runner.app import check_command_line
from hiprl.runner.build import build_simulator
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.sim.layout import load_layout
from hiprl.sim.types import HORIZONS, Action, AgentPose

SIZE = 32
SIMULATOR = {"_target_": "hiprl.sim.kitchen.KitchenSimulator", "width": SIZE, "height": SIZE}
TRAIN_ROOM, TEST_ROOM = "FloorPlan6", "FloorPlan1"


def build_dataset(root: Path, spec: DatasetSpec) -> dict:
    """The dataset of `spec` in `root`, rendered by simulators of the spec's own options."""
    return dataset.build_dataset(root, spec, functools.partial(build_simulator, spec.simulator),
                                 progress=False)


def tiny_spec(**changes) -> DatasetSpec:
    """Two rooms: train 6 frames (shards of 4 and 2), val 3 and test 3 (one shard each)."""
    options = {"simulator": SIMULATOR, "seed": 0, "frames_per_room": 6, "val_frames_per_room": 3,
               "test_frames_per_room": 3, "shard_size": 4, "rooms": (TRAIN_ROOM, TEST_ROOM)}
    return DatasetSpec(**{**options, **changes})


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("perception") / "data"
    summary = build_dataset(root, tiny_spec())
    assert summary["rendered"] == 12 and summary["kept"] == 0
    return root


def manifest_of(root: Path) -> dict:
    return json.loads((root / "manifest.json").read_text())


def copy_of(root: Path, tmp_path: Path) -> Path:
    return Path(shutil.copytree(root, tmp_path / "copy"))


def frames_of(root: Path, split: str):
    """(shard arrays, frame index) of every frame of a split."""
    for entry in manifest_of(root)["shards"]:
        if entry["split"] == split:
            with np.load(root / entry["file"]) as shard:
                arrays = {key: shard[key] for key in shard.files}
            for i in range(entry["frames"]):
                yield arrays, i


def test_frames_agree_with_the_simulator(tiny):
    simulators = {room: KitchenSimulator(room, SIZE, SIZE) for room in (TRAIN_ROOM, TEST_ROOM)}
    try:
        for split in ("train", "val", "test"):
            for arrays, i in frames_of(tiny, split):
                x, z, rotation, horizon = arrays["pose"][i].tolist()
                sim = simulators[str(arrays["scene"][i])]
                sim.reset(int(arrays["episode_seed"][i]), AgentPose(x, z, int(rotation), int(horizon)))
                if arrays["opened"][i]:
                    assert sim.step(Action("OpenObject", str(arrays["opened"][i])), ()).success
                seen = sim.observe(("rgb", "depth", "segmentation"))
                assert np.array_equal(arrays["rgb"][i], seen.rgb)
                np.testing.assert_allclose(arrays["depth"][i].astype(np.float32), seen.depth, rtol=1e-3)
                expected = np.array([IQUAD_CLASSES.index(iquad_class_of_instance(name) or "Background")
                                     for name in seen.instance_ids])[seen.segmentation]
                assert np.array_equal(arrays["classes"][i], expected)
                instances, labelled = arrays["instances"][i], expected > 0
                assert np.array_equal(instances > 0, labelled)
                pairs = set(zip(instances[labelled].tolist(), seen.segmentation[labelled].tolist()))
                assert len({label for label, _ in pairs}) == len(pairs) == len({index for _, index in pairs})
                assert sorted({label for label, _ in pairs}) == list(range(1, len(pairs) + 1))
    finally:
        for sim in simulators.values():
            sim.close()


def test_a_frame_that_opens_opens_its_receptacle_by_the_rules():
    spec = next(r for r in load_layout(TRAIN_ROOM).receptacles if r.openable)
    with KitchenSimulator(TRAIN_ROOM, SIZE, SIZE) as sim:
        closed = render_frame(sim, FramePlan(TRAIN_ROOM, 3, spec.opening_pose, False, spec.object_id, 0.0))
        assert closed["opened"] == "" and not sim.metadata().object(spec.object_id).is_open
        opened = render_frame(sim, FramePlan(TRAIN_ROOM, 3, spec.opening_pose, True, spec.object_id, 0.0))
        assert opened["opened"] == spec.object_id and sim.metadata().object(spec.object_id).is_open
        assert not np.array_equal(opened["rgb"], closed["rgb"])


def test_train_frames_show_their_rooms_in_several_looks_and_val_and_test_in_their_own(tmp_path):
    spec = tiny_spec(looks_per_room=3, val_frames_per_room=0, test_frames_per_room=0, rooms=(TRAIN_ROOM,),
                     shard_size=6)
    assert [spec.frame_plan("train", k).look for k in range(6)] == [0, 0, 1, 1, 2, 2]
    assert {tiny_spec(looks_per_room=3).frame_plan(split, k).look for split in ("val", "test") for k in range(3)} == {0}
    # a look changes the materials and lights, never what a frame shows
    assert all(spec.frame_plan("train", k) == dataclasses.replace(tiny_spec().frame_plan("train", k),
                                                                  look=spec.frame_plan("train", k).look)
               for k in range(6))
    build_dataset(tmp_path / "data", spec)
    frames = next(arrays for arrays, _ in frames_of(tmp_path / "data", "train"))
    with KitchenSimulator(TRAIN_ROOM, SIZE, SIZE, look=2) as dressed:
        plan = spec.frame_plan("train", 4)
        assert np.array_equal(render_frame(dressed, plan)["rgb"], frames["rgb"][4])
    with KitchenSimulator(TRAIN_ROOM, SIZE, SIZE) as own:
        own_frame = render_frame(own, plan)
        assert not np.array_equal(own_frame["rgb"], frames["rgb"][4])
        assert np.array_equal(own_frame["classes"], frames["classes"][4])
    assert manifest_of(tmp_path / "data")["config"]["mode"]["looks_per_room"] == 3


def test_same_options_give_identical_shards(tiny, tmp_path):
    again = tmp_path / "again"
    build_dataset(again, tiny_spec())
    first, second = manifest_of(tiny), manifest_of(again)
    assert [s["sha256"] for s in first["shards"]] == [s["sha256"] for s in second["shards"]]
    for entry in first["shards"]:
        assert (tiny / entry["file"]).read_bytes() == (again / entry["file"]).read_bytes()


def build_killed_after(root, spec, monkeypatch, frames: int = 5) -> None:
    """Build `spec` into `root` as a run killed after rendering `frames` frames would leave it."""
    render, calls = dataset.render_frame, []

    def killed(simulator, plan, hires_rgb=False):
        if len(calls) == frames:
            raise KeyboardInterrupt
        calls.append(plan)
        return render(simulator, plan, hires_rgb)

    monkeypatch.setattr(dataset, "render_frame", killed)
    with pytest.raises(KeyboardInterrupt):
        build_dataset(root, spec)
    monkeypatch.setattr(dataset, "render_frame", render)


def test_a_killed_run_keeps_its_shards_and_renders_only_the_rest(tiny, tmp_path, monkeypatch):
    root = tmp_path / "killed"
    build_killed_after(root, tiny_spec(), monkeypatch)
    assert not manifest_of(root)["complete"]
    with pytest.raises(ConfigError, match="incomplete"):
        open_dataset(root)
    summary = build_dataset(root, tiny_spec())
    assert summary["kept"] == 4 and summary["rendered"] == 8  # the first shard survived the kill
    assert manifest_of(root)["shards"] == manifest_of(tiny)["shards"]
    open_dataset(root)


def test_only_missing_or_corrupt_shards_are_rendered_again(tiny, tmp_path):
    root = copy_of(tiny, tmp_path)
    manifest = manifest_of(root)
    manifest["complete"] = False
    (root / "manifest.json").write_text(json.dumps(manifest))
    (root / "train/shard-00001.npz").unlink()
    corrupt = root / "test/shard-00000.npz"
    corrupt.write_bytes(corrupt.read_bytes()[:-10])
    untouched = {name: (root / name).stat().st_mtime_ns for name in ("train/shard-00000.npz", "val/shard-00000.npz")}
    summary = build_dataset(root, tiny_spec())
    assert summary["rendered"] == 2 + 3 and summary["kept"] == 4 + 3
    assert {name: (root / name).stat().st_mtime_ns for name in untouched} == untouched
    assert manifest_of(root)["shards"] == manifest_of(tiny)["shards"] and manifest_of(root)["complete"]


@pytest.mark.parametrize(("change", "named"), [
    ({"frames_per_room": 5}, "mode.frames_per_room=6, not mode.frames_per_room=5"),
    ({"seed": 1}, "seed=0, not seed=1"),
    ({"simulator": {**SIMULATOR, "width": 16}}, "simulator.width=32, not simulator.width=16"),
    ({"rooms": (TRAIN_ROOM, "FloorPlan7", TEST_ROOM)}, "mode.rooms=[FloorPlan1,FloorPlan6]"),
])
def test_other_options_on_a_dataset_folder_are_refused(tiny, change, named):
    before = (tiny / "manifest.json").read_bytes()
    with pytest.raises(ConfigError) as raised:
        build_dataset(tiny, tiny_spec(**change))
    message = str(raised.value)
    assert "\n" not in message and named in message and "another mode.out" in message and "delete" in message
    assert (tiny / "manifest.json").read_bytes() == before


def test_splits_use_their_rooms_and_val_takes_other_seeds_and_poses(tiny):
    assert manifest_of(tiny)["rooms"] == {"train": [TRAIN_ROOM], "val": [TRAIN_ROOM], "test": [TEST_ROOM]}
    assert set(FrameDataset(tiny, "train").scenes) == set(FrameDataset(tiny, "val").scenes) == {TRAIN_ROOM}
    assert set(FrameDataset(tiny, "test").scenes) == {TEST_ROOM}
    plans = {split: [plan_frame(0, split, room, k) for k in range(300)]
             for split, room in (("train", TRAIN_ROOM), ("val", TRAIN_ROOM), ("test", TEST_ROOM))}
    poses = {split: {(p.pose.cell, p.pose.rotation, p.pose.horizon) for p in plans[split]} for split in plans}
    seeds = {split: {p.episode_seed for p in plans[split]} for split in plans}
    assert not poses["train"] & poses["val"]
    assert not seeds["train"] & seeds["val"] and not seeds["train"] & seeds["test"]
    for drawn in plans.values():
        assert {p.pose.rotation for p in drawn} == {0, 90, 180, 270}
        assert {p.pose.horizon for p in drawn} == set(HORIZONS)
        assert any(p.receptacle for p in drawn) and any(p.opens for p in drawn) and not all(p.opens for p in drawn)
    # train and val share each training room's poses out between them
    train, val = split_poses(0, "train", TRAIN_ROOM), split_poses(0, "val", TRAIN_ROOM)
    assert not set(train) & set(val) and sorted(set(train) | set(val), key=repr) == sorted(
        split_poses(0, "test", TRAIN_ROOM), key=repr)


def test_frames_are_drawn_from_the_seed():
    assert plan_frame(0, "train", TRAIN_ROOM, 7) == plan_frame(0, "train", TRAIN_ROOM, 7)
    assert [plan_frame(0, "train", TRAIN_ROOM, k) for k in range(20)] != [
        plan_frame(1, "train", TRAIN_ROOM, k) for k in range(20)]


def test_the_kitchens_frames_and_options_are_those_of_the_kitchen_only_dataset():
    """The scene families left the kitchens' frames as they were: the digest of these plans and
    the manifest's options were recorded before the houses were added."""
    digest = hashlib.sha256()
    for seed in (0, 7):
        for split, room in (("train", TRAIN_ROOM), ("val", TRAIN_ROOM), ("test", TEST_ROOM), ("train", "FloorPlan30")):
            for k in range(100):
                digest.update(repr(plan_frame(seed, split, room, k)).encode())
    assert digest.hexdigest() == "d82aa8c5f5df0d4e8d5cb4f07b9f291cd39ac2d38d82a9c64b9644a5527f3099"
    spec = DatasetSpec.with_defaults({**SIMULATOR, "_target_": "hiprl.sim.kitchen.KitchenSimulator"}, 0,
                                     frames_per_room=None, val_frames_per_room=None, test_frames_per_room=None,
                                     shard_size=256, rooms=None, looks_per_room=None, train_rooms=None)
    assert spec.command("OUT") == (
        "python -m hiprl mode=dataset mode.out=OUT seed=0 simulator.width=32 simulator.height=32 "
        "mode.frames_per_room=1200 mode.val_frames_per_room=40 mode.test_frames_per_room=200 mode.shard_size=256 "
        "mode.rooms=null mode.looks_per_room=16")
    assert {split: spec.frames(split) for split in ("train", "val", "test")} == {"train": 30_000, "val": 1_000,
                                                                                 "test": 1_000}


def test_a_hires_dataset_stores_the_simulators_finer_view_beside_the_camera_frame(tmp_path):
    simulator = {**SIMULATOR, "hires_scale": 2}
    spec = tiny_spec(simulator=simulator, hires_rgb=True, frames_per_room=2, val_frames_per_room=1,
                     test_frames_per_room=1)
    build_dataset(tmp_path, spec)
    manifest = manifest_of(tmp_path)
    assert manifest["hires_size"] == [2 * SIZE, 2 * SIZE]
    assert "mode.hires_rgb=true" in manifest["command"] and "simulator.hires_scale=2" in manifest["command"]
    with KitchenSimulator(TRAIN_ROOM, SIZE, SIZE, hires_scale=2) as sim:
        for arrays, i in frames_of(tmp_path, "train"):
            x, z, rotation, horizon = arrays["pose"][i].tolist()
            sim.reset(int(arrays["episode_seed"][i]), AgentPose(x, z, int(rotation), int(horizon)))
            if arrays["opened"][i]:
                assert sim.step(Action("OpenObject", str(arrays["opened"][i])), ()).success
            seen = sim.observe(("rgb", "rgb_hires"))
            assert np.array_equal(arrays["rgb_hires"][i], seen.rgb_hires)
            assert np.array_equal(arrays["rgb"][i], seen.rgb)
    item = FrameDataset(tmp_path, "val", image_size=(SIZE, SIZE))[0]
    assert item["rgb_hires"].shape == (3, 2 * SIZE, 2 * SIZE) and item["rgb"].shape == (3, SIZE, SIZE)
    # without hires_rgb the simulator's hires_scale is no option of the dataset's
    assert "hires_scale" not in tiny_spec(simulator=simulator).config()["simulator"]


def test_the_reader_gives_tensors_of_the_shards(tiny):
    frames = FrameDataset(tiny, "train", image_size=(SIZE, SIZE))
    assert len(frames) == 6
    arrays, i = list(frames_of(tiny, "train"))[5]
    item = frames[5]
    assert item["rgb"].shape == (3, SIZE, SIZE) and item["rgb"].dtype == torch.float32
    assert "rgb_hires" not in item and manifest_of(tiny)["hires_size"] is None
    assert 0 <= item["rgb"].min() and item["rgb"].max() <= 1
    assert torch.equal(item["rgb"], torch.from_numpy(arrays["rgb"][i]).permute(2, 0, 1) / 255)
    assert item["depth"].shape == (1, SIZE, SIZE) and (item["depth"] > 0).all()
    assert item["classes"].dtype == item["instances"].dtype == torch.long
    assert torch.equal(item["classes"], torch.from_numpy(arrays["classes"][i]).long())
    assert torch.equal(item["instances"], torch.from_numpy(arrays["instances"][i]).long())
    batch = next(iter(torch.utils.data.DataLoader(frames, batch_size=4)))
    assert batch["rgb"].shape == (4, 3, SIZE, SIZE)
    with pytest.raises(IndexError):
        frames[6]


def _missing_shard(root: Path) -> None:
    (root / "val/shard-00000.npz").unlink()


def _changed_shard(root: Path) -> None:
    shard = root / "train/shard-00000.npz"
    data = bytearray(shard.read_bytes())
    data[len(data) // 2] ^= 0xFF
    shard.write_bytes(bytes(data))


def _edit_manifest(**changes):
    def edit(root: Path) -> None:
        (root / "manifest.json").write_text(json.dumps({**manifest_of(root), **changes}))
    return edit


@pytest.mark.parametrize(("damage", "named"), [
    (lambda root: shutil.rmtree(root), "no perception dataset"),
    (lambda root: (root / "manifest.json").unlink(), "no manifest.json"),
    (_edit_manifest(complete=False), "incomplete"),
    (_missing_shard, "val/shard-00000.npz is missing"),
    (_changed_shard, "train/shard-00000.npz does not match its checksum"),
    (_edit_manifest(classes=["Background", "Mug"]), "other classes"),
    (lambda root: (root / "manifest.json").write_text("{"), "not a perception dataset manifest"),
])
def test_a_bad_folder_fails_in_one_line_naming_the_fix(tiny, tmp_path, damage, named):
    root = copy_of(tiny, tmp_path)
    damage(root)
    with pytest.raises(ConfigError) as raised:
        FrameDataset(root, "train")
    message = str(raised.value)
    assert "\n" not in message and named in message and "python -m hiprl mode=dataset" in message


def test_a_folder_of_another_image_size_fails_naming_the_size(tiny):
    with pytest.raises(ConfigError, match="32x32 frames, not 64x64.*simulator.height=64 simulator.width=64"):
        open_dataset(tiny, image_size=(64, 64))


@pytest.mark.parametrize(("change", "named"), [
    ({"frames_per_room": -1}, "mode.frames_per_room=-1"),
    ({"frames_per_room": 0, "val_frames_per_room": 0, "test_frames_per_room": 0}, "nothing to render"),
    ({"shard_size": 0}, "mode.shard_size=0"),
    ({"seed": -2}, "seed=-2"),
    ({"rooms": ("FloorPlan6", "Kitchen")}, "'Kitchen'"),
    ({"rooms": ("FloorPlan6",)}, "no test room"),
    ({"looks_per_room": 0}, "mode.looks_per_room=0"),
    ({"train_rooms": 26}, "mode.train_rooms=26: must be in 1..25"),
])
def test_bad_options_fail_in_one_line(tmp_path, change, named):
    with pytest.raises(ConfigError) as raised:
        build_dataset(tmp_path / "data", tiny_spec(**change))
    assert "\n" not in str(raised.value) and named in str(raised.value)
    assert not (tmp_path / "data").exists()


def test_a_bad_simulator_option_fails_before_anything_is_written(tmp_path):
    with pytest.raises(ConfigError, match="width"):
        build_dataset(tmp_path / "data", tiny_spec(simulator={**SIMULATOR, "width": 0}))
    assert not (tmp_path / "data").exists()


@pytest.mark.parametrize(("overrides", "named"), [
    (["mode.frames_per_room=many"], "mode.frames_per_room"),
    (["mode.frame_per_room=3"], "frame_per_room"),
    (["mode.rooms=FloorPlan6"], "mode.rooms"),
    (["mode.progress=maybe"], "mode.progress"),
])
def test_the_app_rejects_mistyped_options_in_one_line(overrides, named):
    check_command_line(["mode=dataset"])
    with pytest.raises(HiprlError) as raised:
        check_command_line(["mode=dataset", *overrides])
    assert "\n" not in str(raised.value) and named in str(raised.value)


def run_hiprl(arguments: list[str], run_dir: Path) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "hiprl", *arguments, f"hydra.run.dir={run_dir}"]
    return subprocess.run(command, check=False, capture_output=True, text=True, timeout=300)


def test_the_app_makes_a_dataset_and_its_manifest_command_resumes_it(tmp_path):
    root = tmp_path / "data"
    bad = run_hiprl(["mode=dataset", f"mode.out={root}", "mode.shard_size=0"], tmp_path / "run")
    assert bad.returncode == 2 and bad.stderr.strip().splitlines() == [
        "hiprl: error: mode.shard_size=0: must be at least 1"]
    assert not root.exists()
    made = run_hiprl(["mode=dataset", f"mode.out={root}", f"mode.rooms=[{TEST_ROOM}]", "mode.frames_per_room=0",
                      "mode.val_frames_per_room=0", "mode.test_frames_per_room=3", f"simulator.width={SIZE}",
                      f"simulator.height={SIZE}", "mode.progress=false"], tmp_path / "run")
    assert made.returncode == 0, made.stderr
    manifest = open_dataset(root, image_size=(SIZE, SIZE))
    assert manifest.frames == {"train": 0, "val": 0, "test": 3}
    again = run_hiprl(shlex.split(manifest.command)[3:], tmp_path / "run")
    assert again.returncode == 0, again.stderr
    assert "0 rendered, 3 kept" in again.stdout
