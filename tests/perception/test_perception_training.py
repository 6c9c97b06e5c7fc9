"""Training the perception network: losses fall on synthetic frames, a run resumed from its
checkpoint reaches exactly the weights of an uninterrupted one, and bad settings or datasets
fail in one line before any training starts."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest
import torch

from hiprl.errors import ConfigError
from hiprl.ontology import IQUAD_CLASSES
from hiprl.perception import training
from hiprl.perception.learned import WEIGHTS_FORMAT, load_perception_weights
from hiprl.perception.networks import PerceptionNetworkConfig
from hiprl.perception.training import (
    TRAINING_CHECKPOINT,
    PerceptionTrainingConfig,
    load_training_config,
    train_perception,
)
from hiprl.sim.types import HORIZONS

COLOURS = {"Cabinet": (0.2, 0.3, 0.9), "Mug": (0.9, 0.1, 0.1), "Apple": (0.1, 0.8, 0.2)}
TINY_NETWORK = PerceptionNetworkConfig(stem_width=8, stage_widths=(8, 16, 16), stage_blocks=(1, 1, 1),
                                       decoder_widths=(16, 8))


def synthetic_frames(count: int, size: int = 32, seed: int = 0) -> list[dict[str, torch.Tensor]]:
    """Frames of a flat scene: a grey wall whose depth grows towards the image's top, two
    touching cabinets side by side at 2 m, a mug at 1.2 m in front of one and an apple at
    1.5 m, placed at random, seen at a random horizon. Items are what `FrameDataset` yields."""
    rng = np.random.default_rng(seed)
    rows = np.arange(size, dtype=np.float32)[:, None].repeat(size, axis=1)
    frames = []
    for _ in range(count):
        rgb = np.full((3, size, size), 0.5, dtype=np.float32)
        depth = 2.5 + 1.5 * (1.0 - rows / size)
        classes = np.zeros((size, size), dtype=np.int64)
        instances = np.zeros((size, size), dtype=np.int64)
        top, left = int(rng.integers(2, size // 3)), int(rng.integers(1, size // 3))
        height, width = size // 2, size // 4
        objects = [("Cabinet", top, left, height, width, 2.0), ("Cabinet", top, left + width, height, width, 2.0),
                   ("Mug", top + height - 6, left + 2, 4, 4, 1.2)]
        apple_row, apple_col = int(rng.integers(1, size - 5)), size - 6
        objects.append(("Apple", apple_row, apple_col, 4, 4, 1.5))
        for instance, (name, row, col, h, w, distance) in enumerate(objects, start=1):
            rgb[:, row:row + h, col:col + w] = np.asarray(COLOURS[name], dtype=np.float32)[:, None, None]
            depth[row:row + h, col:col + w] = distance
            classes[row:row + h, col:col + w] = IQUAD_CLASSES.index(name)
            instances[row:row + h, col:col + w] = instance
        pose = torch.tensor([0.0, 0.0, 0.0, float(rng.choice(HORIZONS))])
        frames.append({"rgb": torch.from_numpy(rgb), "depth": torch.from_numpy(depth[None].astype(np.float32)),
                       "classes": torch.from_numpy(classes), "instances": torch.from_numpy(instances), "pose": pose})
    return frames


def tiny_config(**overrides) -> PerceptionTrainingConfig:
    values = {"epochs": 2, "batch_size": 2, "learning_rate": 5e-3, "final_learning_rate": 5e-4, "warmup_steps": 0,
              "class_weight_frames": 8, "checkpoint_every": 2, "log_every": 1, "threads": 1, "progress": False,
              "network": TINY_NETWORK}
    return PerceptionTrainingConfig(**{**values, **overrides})


def final_weights(path) -> dict[str, torch.Tensor]:
    return torch.load(path, weights_only=True)["state_dict"]


def test_the_shipped_settings_are_the_dataclass_defaults():
    assert load_training_config() == PerceptionTrainingConfig()


def test_a_few_steps_reduce_the_loss(tmp_path):
    result = train_perception(tiny_config(epochs=10), synthetic_frames(8), synthetic_frames(2, seed=1), tmp_path)
    rows = [json.loads(line) for line in (tmp_path / "learning_curve.jsonl").read_text().splitlines()]
    losses = [row["loss"] for row in rows if row["loss"] is not None]
    assert len(losses) == 40
    assert np.mean(losses[-5:]) < 0.5 * np.mean(losses[:5])
    validations = [row for row in rows if row["val_mean_iou"] is not None]
    assert [row["epoch"] for row in validations] == list(range(1, 11))
    assert validations[-1]["val_depth_abs_rel"] < validations[0]["val_depth_abs_rel"]
    assert (tmp_path / "learning_curve.csv").read_text().count("\n") == len(rows) + 1
    network, contents = load_perception_weights(result.weights, image_size=[32, 32])
    assert contents["format"] == WEIGHTS_FORMAT and contents["classes"] == list(IQUAD_CLASSES)
    assert network.config == TINY_NETWORK and contents["steps"] == result.steps == 40
    assert contents["metrics"] == result.metrics and set(result.metrics) >= {
        "val_mean_iou", "val_depth_abs_rel", "val_depth_rmse", "val_depth_delta1", "val_recall_Mug"}


def test_a_resumed_run_reaches_the_uninterrupted_weights(tmp_path, monkeypatch):
    config, train_set, val_set = tiny_config(), synthetic_frames(6), synthetic_frames(2, seed=1)
    uninterrupted = train_perception(config, train_set, val_set, tmp_path / "once")

    losses, calls = training.perception_losses, []

    def killed_during_step_six(*args):
        calls.append(1)
        if len(calls) == 6:  # after step 4's checkpoint and step 5's curve row
            raise KeyboardInterrupt
        return losses(*args)

    monkeypatch.setattr(training, "perception_losses", killed_during_step_six)
    with pytest.raises(KeyboardInterrupt):
        train_perception(config, train_set, val_set, tmp_path / "twice")
    assert torch.load(tmp_path / "twice" / TRAINING_CHECKPOINT, weights_only=True)["step"] == 4
    monkeypatch.setattr(training, "perception_losses", losses)
    resumed = train_perception(config, train_set, val_set, tmp_path / "twice")

    expected, got = final_weights(uninterrupted.weights), final_weights(resumed.weights)
    assert expected.keys() == got.keys()
    assert all(torch.equal(expected[name], got[name]) for name in expected)

    def curve(run):
        rows = [json.loads(line) for line in (tmp_path / run / "learning_curve.jsonl").read_text().splitlines()]
        return [{k: v for k, v in row.items() if k != "wall_seconds"} for row in rows]

    assert curve("twice") == curve("once")


def test_resuming_with_other_settings_or_frames_fails_in_one_line(tmp_path):
    train_set, val_set = synthetic_frames(2), synthetic_frames(2, seed=1)
    train_perception(tiny_config(epochs=1), train_set, val_set, tmp_path)
    with pytest.raises(ConfigError, match=r"other settings \(training.learning_rate=0.005 there, 0.001 now\)") as error:
        train_perception(tiny_config(epochs=1, learning_rate=1e-3), train_set, val_set, tmp_path)
    assert "\n" not in str(error.value)
    with pytest.raises(ConfigError, match=r"other settings \(frames.train=2 there, 4 now\)"):
        train_perception(tiny_config(epochs=1), synthetic_frames(4), val_set, tmp_path)


@pytest.mark.parametrize(("overrides", "message"), [
    ({"batch_size": 0}, "training.batch_size=0: must be at least 1"),
    ({"epochs": "many"}, "training.epochs='many': expected int"),
    ({"learning_rat": 1e-3}, "training.learning_rat: unknown key"),
    ({"augmentation": {"hue": 0.7}}, "augmentation.hue=0.7: must be in 0..0.5 turns"),
    ({"network": {"stage_widths": [8, 0]}}, r"network.stage_widths=\[8, 0\]: expected positive integers"),
    ({"network": {"decoder_widths": [8]}}, "network.decoder_widths needs 3 entries"),
    ({"network": {"classes": 1}}, "network.classes=1: needs background and at least one class"),
])
def test_bad_settings_fail_in_one_line(overrides, message):
    with pytest.raises(ConfigError, match=message) as error:
        load_training_config(overrides=overrides)
    assert "\n" not in str(error.value)


def test_unknown_settings_name_the_ones_there_are():
    with pytest.raises(ConfigError, match=r"no perception training settings fast.yaml .* \(available: default\)"):
        load_training_config("fast")


def with_hires(frames: list[dict[str, torch.Tensor]], scale: int = 2) -> list[dict[str, torch.Tensor]]:
    """The frames with an `rgb_hires` image: each pixel of `rgb` as a scale x scale block."""
    return [{**frame, "rgb_hires": frame["rgb"].repeat_interleave(scale, 1).repeat_interleave(scale, 2)}
            for frame in frames]


def test_a_network_for_finer_images_trains_on_rgb_hires_and_its_weights_say_so(tmp_path):
    config = tiny_config(network=dataclasses.replace(TINY_NETWORK, input_scale=2))
    result = train_perception(config, with_hires(synthetic_frames(4)), with_hires(synthetic_frames(2, seed=1)),
                              tmp_path)
    network, contents = load_perception_weights(result.weights, image_size=(32, 32))
    assert network.config.input_scale == 2 and contents["image_size"] == [32, 32]


def test_a_network_for_finer_images_refuses_frames_without_them_in_one_line(tmp_path):
    config = tiny_config(network=dataclasses.replace(TINY_NETWORK, input_scale=2))
    with pytest.raises(ConfigError, match=r"network.input_scale=2 reads 64x64 rgb_hires images of 32x32 frames; "
                                          r"the dataset's train split holds no rgb_hires images: .*mode.hires_rgb=true"):
        train_perception(config, synthetic_frames(2), synthetic_frames(1, seed=1), tmp_path)
    with pytest.raises(ConfigError, match="the dataset's val split holds 32x32 rgb_hires images"):
        train_perception(config, with_hires(synthetic_frames(2)), with_hires(synthetic_frames(1), scale=1), tmp_path)


def test_a_network_with_finer_outputs_trains_on_frames_at_their_size_for_the_camera_they_halve(tmp_path):
    """Frames rendered at twice the camera's size are its labels; the weights are for the camera."""
    config = tiny_config(network=dataclasses.replace(TINY_NETWORK, input_scale=2, output_scale=2, space_to_depth=True))
    result = train_perception(config, synthetic_frames(4, size=64), synthetic_frames(2, size=64, seed=1), tmp_path)
    network, contents = load_perception_weights(result.weights, image_size=(32, 32))
    assert network.config.output_scale == 2 and contents["image_size"] == [32, 32]
    with pytest.raises(ConfigError, match=r"40x40 frames: the network needs sides that are multiples of 16 "
                                          r"\(2 \*\* its 3 stages, times network.output_scale=2\)"):
        train_perception(config, synthetic_frames(2, size=40), synthetic_frames(1, size=40), tmp_path / "odd")


def test_frames_the_network_cannot_halve_enough_fail_in_one_line(tmp_path):
    with pytest.raises(ConfigError, match="30x30 frames: the network needs sides that are multiples of 8"):
        train_perception(tiny_config(), synthetic_frames(2, size=30), synthetic_frames(1, size=30), tmp_path)


@pytest.mark.parametrize(("arguments", "message"), [
    (["mode.dataset={tmp}", "+mode.training.batch_size=0"], "training.batch_size=0: must be at least 1"),
    (["+mode.training.network.stage_blocks=[1,2]"], "network.stage_blocks has 2 entries, stage_widths 4"),
    (["mode.dataset={tmp}/nowhere"], "{tmp}/nowhere"),
])
def test_the_command_fails_in_one_line_before_training(tmp_path, arguments, message):
    command = [sys.executable, "-m", "hiprl", "mode=perception_train",
               *(argument.format(tmp=tmp_path) for argument in arguments), f"hydra.run.dir={tmp_path}/run"]
    result = subprocess.run(command, check=False, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("hiprl: error: ") and message.format(tmp=tmp_path) in lines[0]
    assert not (tmp_path / "run" / TRAINING_CHECKPOINT).exists()
