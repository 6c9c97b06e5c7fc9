"""Learned perception for the houses (`task=eqa perception=learned`): a house dataset is labelled
in EQA's classes, keeps the training houses for train and val and the unseen ones for test, and
resumes; weights for another vocabulary are refused in one line naming the commands that make
the right ones; a network trained on house frames loads for a house simulator and names its
detections in EQA's classes, with the pixels, boxes and colours the GT detector gives."""

from __future__ import annotations

import dataclasses
import functools
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from test_dataset import build_killed_after, frames_of, manifest_of
from test_networks import perfect_outputs
from test_perception_training import TINY_NETWORK

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.artifacts import CheckpointError, save_checkpoint
from hiprl.errors import ConfigError
from hiprl.ontology import EQA, IQUAD, IQUAD_CLASSES
from hiprl.perception import GroundTruthDetector, dataset, learned
from hiprl.perception.colour import colour_feature, colour_pixels
from hiprl.perception.dataset import DatasetSpec, FrameDataset, open_dataset, split_poses
from hiprl.perception.labels import class_in_vocabulary, label_classes
from hiprl.perception.learned import WEIGHTS_FORMAT, LearnedDetector
from hiprl.perception.networks import PerceptionNetwork, PerceptionNetworkConfig
from hiprl.perception.scenes import HOUSES
from hiprl.perception.training import PerceptionTrainingConfig, train_perception
from hiprl.runner.app import check_command_line
from hiprl.runner.build import build, build_simulator
from hiprl.sim.house import HouseSimulator
from hiprl.sim.house_layout import load_house
from hiprl.sim.types import AgentPose

SIZE = 32
SIMULATOR = {"_target_": "hiprl.sim.house.HouseSimulator", "width": SIZE, "height": SIZE}
TRAIN_HOUSES, TEST_HOUSE = ("house-train-12", "house-train-17"), "house-unseen-10"  # small ones: quick to plan
EQA_LABELS = label_classes(EQA)
DATASET_COMMAND = "python -m hiprl mode=dataset simulator=house"
TRAIN_COMMAND = "python -m hiprl mode=perception_train"


def tiny_spec(**changes) -> DatasetSpec:
    """Three houses: train 2 x 4 frames (two shards of 4), val 2 x 2 and test 3 (one shard each)."""
    options = {"simulator": SIMULATOR, "seed": 0, "frames_per_room": 4, "val_frames_per_room": 2,
               "test_frames_per_room": 3, "shard_size": 4, "rooms": (*TRAIN_HOUSES, TEST_HOUSE)}
    return DatasetSpec(**{**options, **changes})


def build_dataset(root: Path, spec: DatasetSpec) -> dict:
    return dataset.build_dataset(root, spec, functools.partial(build_simulator, spec.simulator), progress=False)


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("houses") / "data"
    summary = build_dataset(root, tiny_spec())
    assert summary["rendered"] == 15 and summary["kept"] == 0
    return root


def test_house_frames_are_labelled_in_eqa_classes_and_agree_with_the_simulator(tiny):
    assert manifest_of(tiny)["classes"] == list(EQA_LABELS)
    seen = set()
    simulators = {house: HouseSimulator(house, SIZE, SIZE) for house in (*TRAIN_HOUSES, TEST_HOUSE)}
    try:
        for split in ("train", "val", "test"):
            for arrays, i in frames_of(tiny, split):
                x, z, rotation, horizon = arrays["pose"][i].tolist()
                sim = simulators[str(arrays["scene"][i])]
                sim.reset(int(arrays["episode_seed"][i]), AgentPose(x, z, int(rotation), int(horizon)))
                view = sim.observe(("rgb", "depth", "segmentation"))
                assert arrays["opened"][i] == ""  # nothing in a house opens
                assert np.array_equal(arrays["rgb"][i], view.rgb)
                np.testing.assert_allclose(arrays["depth"][i].astype(np.float32), view.depth, rtol=1e-3)
                names = [class_in_vocabulary(name, EQA) or "Background" for name in view.instance_ids]
                expected = np.array([EQA_LABELS.index(name) for name in names])[view.segmentation]
                assert np.array_equal(arrays["classes"][i], expected)
                assert np.array_equal(arrays["instances"][i] > 0, expected > 0)
                seen |= {EQA_LABELS[label] for label in np.unique(expected) if label}
    finally:
        for sim in simulators.values():
            sim.close()
    assert "doorway" in seen and len(seen) >= 4, seen  # furniture of several classes, and door frames


def test_train_and_val_take_training_houses_and_test_the_unseen_ones(tiny):
    assert manifest_of(tiny)["rooms"] == {"train": list(TRAIN_HOUSES), "val": list(TRAIN_HOUSES),
                                          "test": [TEST_HOUSE]}
    assert set(FrameDataset(tiny, "train").scenes) == set(FrameDataset(tiny, "val").scenes) == set(TRAIN_HOUSES)
    assert set(FrameDataset(tiny, "test").scenes) == {TEST_HOUSE}
    # mode=dataset's defaults for the houses: the first 250 training houses, every unseen one
    spec = DatasetSpec.with_defaults(SIMULATOR, 0, frames_per_room=None, val_frames_per_room=None,
                                     test_frames_per_room=None, shard_size=256, rooms=None, looks_per_room=None,
                                     train_rooms=None)
    assert spec.split_rooms("train") == spec.split_rooms("val") == tuple(f"house-train-{i}" for i in range(250))
    assert spec.split_rooms("test") == tuple(f"house-unseen-{i}" for i in range(68))
    assert {split: spec.frames(split) for split in ("train", "val", "test")} == {"train": 30_000, "val": 1_000,
                                                                                 "test": 1_020}
    # val holds out poses of the training houses; about half the frames look at an object
    house = TRAIN_HOUSES[0]
    assert not set(split_poses(0, "train", house, HOUSES)) & set(split_poses(0, "val", house, HOUSES))
    plans = [dataset.plan_frame(0, "train", house, k, family=HOUSES) for k in range(200)]
    looking = [plan for plan in plans if plan.receptacle is not None]
    assert 60 <= len(looking) <= 140 and not any(plan.opens for plan in plans)
    assert {plan.receptacle for plan in looking} <= {obj.object_id for obj in load_house(house).objects}


def test_a_killed_house_run_keeps_its_shards_and_renders_only_the_rest(tiny, tmp_path, monkeypatch):
    root = tmp_path / "killed"
    build_killed_after(root, tiny_spec(), monkeypatch)
    summary = build_dataset(root, tiny_spec())
    assert summary["kept"] == 4 and summary["rendered"] == 11
    assert manifest_of(root)["shards"] == manifest_of(tiny)["shards"]  # the same bytes as an uninterrupted run
    open_dataset(root)


@pytest.mark.parametrize(("change", "named"), [
    ({"looks_per_room": 2}, "mode.looks_per_room=2: houses have one look each"),
    ({"rooms": ("house-train-12", "FloorPlan1")},
     "unknown room 'FloorPlan1' (houses are house-train-0..647 and house-unseen-0..67)"),
    ({"rooms": ("house-train-12", "house-unseen-68")}, "unknown room 'house-unseen-68'"),
    ({"train_rooms": 0}, "mode.train_rooms=0: must be in 1..648"),
    ({"train_rooms": 10}, "has no train room (house-train-0..house-train-9)"),
    ({"rooms": (TEST_HOUSE,)}, "has no train room"),
])
def test_bad_house_options_fail_in_one_line(tmp_path, change, named):
    with pytest.raises(ConfigError) as raised:
        build_dataset(tmp_path / "data", tiny_spec(**change))
    assert "\n" not in str(raised.value) and named in str(raised.value)
    assert not (tmp_path / "data").exists()


def test_a_house_dataset_is_not_resumed_as_a_kitchen_one(tiny):
    kitchen = {"_target_": "hiprl.sim.kitchen.KitchenSimulator", "width": SIZE, "height": SIZE}
    with pytest.raises(ConfigError, match="with 31 classes, not version 1 with IQUAD's 21 classes") as raised:
        build_dataset(tiny, tiny_spec(simulator=kitchen, rooms=("FloorPlan6", "FloorPlan1")))
    assert "\n" not in str(raised.value)


def test_the_app_makes_a_house_dataset_and_its_manifest_command_resumes_it(tmp_path):
    def run(arguments):
        command = [sys.executable, "-m", "hiprl", *arguments, f"hydra.run.dir={tmp_path}/run"]
        return subprocess.run(command, check=False, capture_output=True, text=True, timeout=300)

    root = tmp_path / "data"
    made = run(["mode=dataset", "simulator=house", f"mode.out={root}", f"mode.rooms=[{TEST_HOUSE}]",
                "mode.frames_per_room=0", "mode.val_frames_per_room=0", "mode.test_frames_per_room=2",
                f"simulator.width={SIZE}", f"simulator.height={SIZE}", "mode.progress=false"])
    assert made.returncode == 0, made.stderr
    manifest = open_dataset(root, image_size=(SIZE, SIZE))
    assert manifest.classes == list(EQA_LABELS) and manifest.frames == {"train": 0, "val": 0, "test": 2}
    assert manifest.command.startswith(f"{DATASET_COMMAND} mode.out={root} ")
    again = run(shlex.split(manifest.command)[3:])
    assert again.returncode == 0, again.stderr
    assert "0 rendered, 2 kept" in again.stdout


def tiny_weights(path: Path, classes) -> Path:
    """An untrained tiny network's weights file, for `classes`."""
    network = PerceptionNetwork(dataclasses.replace(TINY_NETWORK, classes=len(classes)))
    save_checkpoint(path, checkpoint_format=WEIGHTS_FORMAT, contents={
        "state_dict": network.state_dict(), "network": network.config.to_dict(), "classes": list(classes),
        "image_size": [SIZE, SIZE]})
    return path


def test_weights_for_another_vocabulary_fail_in_one_line_naming_the_commands(tmp_path, monkeypatch):
    kitchen = tiny_weights(tmp_path / "kitchen.pt", IQUAD_CLASSES)
    house = tiny_weights(tmp_path / "house.pt", EQA_LABELS)
    assert LearnedDetector(str(house), vocabulary=EQA).classes == EQA_LABELS
    cases = [
        (str(kitchen), EQA, "was trained for IQUAD's 21 classes, not EQA's 31 classes", DATASET_COMMAND),
        (str(house), IQUAD, "was trained for EQA's 31 classes, not IQUAD's 21 classes",
         "python -m hiprl mode=dataset"),
    ]
    shipped = tmp_path / "perception_eqa.pt"  # the package's EQA weights, before they are made
    monkeypatch.setitem(learned.SHIPPED_WEIGHTS, EQA.name, shipped)
    cases.append((None, EQA, f"no perception weights at {shipped}", DATASET_COMMAND))
    for checkpoint, vocabulary, message, command in cases:
        with pytest.raises(CheckpointError) as raised:
            LearnedDetector(checkpoint, vocabulary=vocabulary)
        text = str(raised.value)
        assert "\n" not in text and message in text and f"`{command} mode.out=DIR`" in text, text
        assert TRAIN_COMMAND in text and str(learned.SHIPPED_WEIGHTS[vocabulary.name]) in text


@pytest.mark.parametrize("choice", ["learned", "learned_masks", "learned_depth"])
def test_the_config_gives_the_detector_the_simulators_vocabulary(choice, tmp_path, compose_app):
    check_command_line(["task=eqa", f"perception={choice}"])
    for task, vocabulary in (("iqa", IQUAD), ("eqa", EQA)):
        node = compose_app(f"task={task}", f"perception={choice}").perception
        learned_node = node.depth_estimator if choice == "learned_depth" else node
        assert build(learned_node.vocabulary) is vocabulary
    weights = tiny_weights(tmp_path / "kitchen.pt", IQUAD_CLASSES)
    with pytest.raises(CheckpointError, match="trained for IQUAD's 21 classes, not EQA's 31 classes"):
        build(compose_app("task=eqa", "perception=learned", f"perception.checkpoint={weights}").perception)


@pytest.fixture(scope="module")
def house_weights(tiny, tmp_path_factory) -> Path:
    """A tiny network trained for two steps on the tiny house dataset."""
    train, val = FrameDataset(tiny, "train", (SIZE, SIZE)), FrameDataset(tiny, "val", (SIZE, SIZE))
    config = PerceptionTrainingConfig(epochs=1, batch_size=4, learning_rate=5e-3, final_learning_rate=5e-4,
                                      warmup_steps=0, class_weight_frames=8, checkpoint_every=100, log_every=1,
                                      threads=1, progress=False,
                                      network=dataclasses.replace(TINY_NETWORK, classes=None))  # the dataset's
    run = tmp_path_factory.mktemp("house_training")
    result = train_perception(config, train, val, run, classes=train.manifest.classes)
    assert result.steps == 2 and result.vocabulary is EQA
    curve = (run / "learning_curve.csv").read_text().splitlines()[0].split(",")
    assert "val_recall_sofa" in curve and "val_recall_doorway" in curve and "val_recall_Mug" not in curve
    return result.weights


def test_weights_trained_on_house_frames_describe_themselves(house_weights):
    contents = torch.load(house_weights, weights_only=True)
    assert contents["classes"] == list(EQA_LABELS) and contents["vocabulary"] == "eqa"
    assert contents["image_size"] == [SIZE, SIZE] and contents["network"]["classes"] == len(EQA_LABELS)


def test_a_dataset_of_other_classes_than_the_settings_fails_in_one_line(tiny, tmp_path):
    train, val = FrameDataset(tiny, "train"), FrameDataset(tiny, "val")
    config = PerceptionTrainingConfig(network=PerceptionNetworkConfig(classes=21), progress=False)
    with pytest.raises(ConfigError, match="network.classes=21: the dataset labels EQA's 31 classes") as raised:
        train_perception(config, train, val, tmp_path, classes=train.manifest.classes)
    assert "\n" not in str(raised.value) and not any(tmp_path.iterdir())


def looking_view(house: str):
    """A house simulator and its view from the pose that looks at the house's first object."""
    sim = HouseSimulator(house, SIZE, SIZE)
    pose = load_house(house).receptacles[0].opening_pose
    return sim, sim.reset(0, pose, modalities=("rgb", "depth", "segmentation"))


def test_a_network_trained_on_house_frames_detects_eqa_classes_in_a_house(house_weights, compose_app):
    node = compose_app("task=eqa", "perception=learned", f"perception.checkpoint={house_weights}",
                    f"simulator.width={SIZE}", f"simulator.height={SIZE}").perception
    detector = build(node, min_score=0.0, centre_threshold=-1e9, min_pixels=1)  # every group the network makes
    assert isinstance(detector, LearnedDetector) and detector.classes == EQA_LABELS
    sim, view = looking_view(TEST_HOUSE)
    with sim:
        detections = detector.detect(view, sim.intrinsics)
    assert detections
    for detection in detections:
        assert detection.object_class in EQA.classes and detection.instance_id is None
        assert detection.pixels >= 1 and detection.colour is not None
        assert np.all(np.asarray(detection.box.min) <= np.asarray(detection.box.max))


class PerfectNetwork(torch.nn.Module):
    """Outputs that reproduce one house view's true EQA classes, instances and depth."""

    def __init__(self, view):
        super().__init__()
        names = [class_in_vocabulary(name, EQA) or "Background" for name in view.instance_ids]
        instances = torch.from_numpy(view.segmentation.astype(np.int64))
        self.outputs = perfect_outputs(torch.tensor([EQA_LABELS.index(n) for n in names])[instances], instances,
                                       len(EQA_LABELS))
        self.outputs["log_depth"] = torch.from_numpy(np.log(view.depth))[None, None]

    def forward(self, rgb, floor):
        return self.outputs


def test_learned_detections_in_a_house_are_named_sized_and_coloured_as_the_gt_detectors(house_weights):
    sim, view = looking_view(TRAIN_HOUSES[0])
    with sim:
        intrinsics = sim.intrinsics
    # the GT detector's pixel floor, so that a small thing on furniture is kept by both or neither
    detector = LearnedDetector(str(house_weights), vocabulary=EQA, min_score=0.0, min_receptacle_pixels=4)
    detector.network = PerfectNetwork(view)
    mine = sorted(detector.detect(view, intrinsics), key=lambda d: (d.object_class, d.box.min))
    truth = sorted(GroundTruthDetector().detect(view, intrinsics), key=lambda d: (d.object_class, d.box.min))
    assert len(truth) >= 2 and all(d.object_class in EQA.classes for d in truth)
    assert [(d.object_class, d.pixels) for d in mine] == [(d.object_class, d.pixels) for d in truth]
    # A learned mask's colour is read from its interior (`colour_pixels`), the GT's from all of it.
    interiors = {(class_in_vocabulary(name, EQA), int((view.segmentation == index).sum())):
                 colour_feature(colour_pixels(view.rgb, view.segmentation == index))
                 for index, name in enumerate(view.instance_ids) if (view.segmentation == index).any()}
    assert [d.colour for d in mine] == [interiors[d.object_class, d.pixels] for d in truth]
    for learned_detection, true in zip(mine, truth, strict=True):
        np.testing.assert_allclose(learned_detection.box.min, true.box.min, atol=1e-5)
        np.testing.assert_allclose(learned_detection.box.max, true.box.max, atol=1e-5)
