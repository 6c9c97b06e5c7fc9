"""The perception network's shapes, size and determinism, and instance extraction: the
inverse of the instance targets, splitting touching objects of one class at their centres."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from synthetic_views import intrinsics, render

from hiprl.errors import ConfigError
from hiprl.ontology import IQUAD_CLASSES
from hiprl.perception.networks import (
    PerceptionNetwork,
    PerceptionNetworkConfig,
    extract_instances,
    floor_inverse_depth,
    fused_for_inference,
    instance_targets,
)
from hiprl.sim.types import HORIZONS, AgentPose

CABINET, MUG = IQUAD_CLASSES.index("Cabinet"), IQUAD_CLASSES.index("Mug")
TINY = PerceptionNetworkConfig(stem_width=8, stage_widths=(8, 16, 16), stage_blocks=(1, 1, 1), decoder_widths=(16, 8))


def perfect_outputs(classes: torch.Tensor, instances: torch.Tensor,
                    labels: int = len(IQUAD_CLASSES)) -> dict[str, torch.Tensor]:
    """What a network of `labels` classes that got one frame exactly right would output."""
    centre, offsets, _ = instance_targets(classes, instances, sigma=2.0)
    logits = torch.nn.functional.one_hot(classes, labels).permute(2, 0, 1).float() * 10.0
    return {"class_logits": logits[None], "centre": centre[None], "offsets": offsets[None],
            "log_depth": torch.zeros(1, 1, *classes.shape)}


def two_cabinets_and_a_mug() -> tuple[torch.Tensor, torch.Tensor]:
    """Two cabinet doors side by side (touching, one class) and a mug in front of the left one."""
    classes = torch.zeros(32, 32, dtype=torch.int64)
    instances = torch.zeros(32, 32, dtype=torch.int64)
    classes[8:24, 4:14], instances[8:24, 4:14] = CABINET, 1
    classes[8:24, 14:24], instances[8:24, 14:24] = CABINET, 2
    classes[18:22, 6:10], instances[18:22, 6:10] = MUG, 3
    return classes, instances


def test_outputs_have_the_image_size_and_the_class_count():
    network = PerceptionNetwork(TINY).eval()
    outputs = network(torch.rand(2, 3, 32, 48), torch.rand(2, 1, 32, 48))
    assert {name: tuple(value.shape) for name, value in outputs.items()} == {
        "class_logits": (2, 21, 32, 48), "centre": (2, 1, 32, 48), "offsets": (2, 2, 32, 48),
        "log_depth": (2, 1, 32, 48)}


@pytest.mark.parametrize("scale", [2, 4])
def test_a_network_for_finer_images_predicts_at_the_outputs_size(scale):
    config = dataclasses.replace(TINY, input_scale=scale)
    assert config.rgb_modality == "rgb_hires" and TINY.rgb_modality == "rgb"
    network = PerceptionNetwork(config).eval()
    outputs = network(torch.rand(2, 3, 32 * scale, 48 * scale), torch.rand(2, 1, 32 * scale, 48 * scale))
    assert {name: tuple(value.shape[-2:]) for name, value in outputs.items()} == dict.fromkeys(outputs, (32, 48))
    # the first weights' stem is the first layer of every stem: their keys are unchanged
    assert set(PerceptionNetwork(TINY).state_dict()) < set(network.state_dict())


@pytest.mark.parametrize(("input_scale", "output_scale", "space_to_depth"),
                         [(2, 2, False), (2, 2, True), (4, 2, True), (4, 4, True), (2, 1, True)])
def test_a_network_with_finer_outputs_predicts_at_their_size(input_scale, output_scale, space_to_depth):
    config = dataclasses.replace(TINY, input_scale=input_scale, output_scale=output_scale,
                                 space_to_depth=space_to_depth)
    assert config.rgb_modality == "rgb_hires"
    assert config.label_rgb_key == ("rgb" if input_scale == output_scale else "rgb_hires")
    network = PerceptionNetwork(config).eval()
    with torch.inference_mode():
        outputs = network(torch.rand(2, 3, 16 * input_scale, 24 * input_scale),
                          torch.rand(2, 1, 16 * input_scale, 24 * input_scale))
    size = (16 * output_scale, 24 * output_scale)
    assert {name: tuple(value.shape[-2:]) for name, value in outputs.items()} == dict.fromkeys(outputs, size)
    # a sub-pixel for each finer output pixel: the heads' last layers are output_scale ** 2 times as wide
    assert network.segmentation.head.out.out_channels == (21 + 3) * output_scale ** 2
    assert network.depth.head.out.out_channels == output_scale ** 2


def test_sub_pixels_land_where_they_belong():
    """The head's channel k of an output is sub-pixel (k // o, k % o) of each camera pixel."""
    config = dataclasses.replace(TINY, input_scale=2, output_scale=2, space_to_depth=True)
    network = PerceptionNetwork(config).eval()
    with torch.no_grad():
        network.depth.head.out.bias.copy_(torch.log(torch.tensor([1.0, 2.0, 3.0, 4.0])))
    with torch.inference_mode():
        depth = network(torch.rand(1, 3, 32, 32), torch.rand(1, 1, 32, 32))["log_depth"].exp()[0, 0]
    torch.testing.assert_close(depth[:2, :2], torch.tensor([[1.0, 2.0], [3.0, 4.0]]))
    torch.testing.assert_close(depth[10:12, 6:8], torch.tensor([[1.0, 2.0], [3.0, 4.0]]))


def test_fusion_keeps_the_outputs_of_a_network_with_finer_outputs():
    config = dataclasses.replace(TINY, input_scale=2, output_scale=2, space_to_depth=True)
    torch.manual_seed(4)
    network = PerceptionNetwork(config)
    for module in network.modules():
        if isinstance(module, torch.nn.BatchNorm2d):
            module.running_mean.uniform_(-0.5, 0.5)
            module.running_var.uniform_(0.5, 2.0)
    network.eval()
    image, floor = torch.rand(1, 3, 64, 64), floor_inverse_depth(torch.tensor([30.0]), intrinsics(64), 64, 64)
    with torch.inference_mode():
        outputs = network(image, floor)
        fused = fused_for_inference(network)(image.contiguous(memory_format=torch.channels_last),
                                             floor.contiguous(memory_format=torch.channels_last))
    for name in outputs:
        torch.testing.assert_close(fused[name], outputs[name], atol=1e-4, rtol=1e-4)


def test_the_default_network_is_small_and_starts_at_a_typical_depth():
    network = PerceptionNetwork(PerceptionNetworkConfig()).eval()
    assert sum(p.numel() for p in network.parameters()) < 1_500_000  # under 6 MB of float32
    with torch.inference_mode():
        depth = network(torch.rand(1, 3, 64, 64), torch.rand(1, 1, 64, 64))["log_depth"].exp()
    torch.testing.assert_close(depth, torch.full_like(depth, 2.0))


def test_extraction_inverts_the_targets_and_splits_touching_cabinets():
    classes, instances = two_cabinets_and_a_mug()
    found = extract_instances(perfect_outputs(classes, instances))[0]
    truth = {(CABINET, 1), (CABINET, 2), (MUG, 3)}
    assert len(found) == 3
    masks = {(instance.object_class, int(instances[torch.from_numpy(instance.mask)].unique().item()))
             for instance in found}
    assert masks == truth
    for instance in found:
        identity = instances[torch.from_numpy(instance.mask)][0]
        np.testing.assert_array_equal(instance.mask, (instances == identity).numpy())
        assert 0.9 < instance.score <= 1.0


def test_a_small_object_whose_centre_was_missed_still_stands_apart():
    classes, instances = two_cabinets_and_a_mug()
    outputs = perfect_outputs(classes, instances)
    outputs["centre"][0, 0, 16:24, 4:12] = 0.0  # the mug's centre peak is gone: it votes for a cabinet's
    found = extract_instances(outputs, min_pixels=4)[0]
    assert sorted(instance.object_class for instance in found) == [MUG, CABINET, CABINET]


def test_nothing_is_an_instance_without_a_confident_centre_or_object_pixels():
    classes, instances = two_cabinets_and_a_mug()
    outputs = perfect_outputs(classes, instances)
    assert extract_instances({**outputs, "centre": outputs["centre"] * 0.05})[0] == []
    background = perfect_outputs(torch.zeros_like(classes), torch.zeros_like(instances))
    assert extract_instances({**background, "centre": outputs["centre"]})[0] == []


@pytest.mark.parametrize("horizon", HORIZONS)
def test_the_geometry_channel_is_the_inverse_depth_of_the_floor(horizon):
    floor_depth = render({}, AgentPose(0.0, 0.0, rotation=90, horizon=horizon), size=32).depth  # the floor alone
    channel = floor_inverse_depth(torch.tensor([float(horizon)]), intrinsics(32), 32, 32)[0, 0].numpy()
    sees_floor = np.isfinite(floor_depth)
    assert sees_floor.any() == (horizon > -30)  # looking up 30 degrees, the lowest ray is level
    np.testing.assert_allclose(channel[sees_floor] * floor_depth[sees_floor], 1.0, rtol=1e-4)
    np.testing.assert_array_equal(channel[~sees_floor], 0.0)


def test_flipped_targets_are_the_targets_of_the_flipped_frame():
    classes, instances = two_cabinets_and_a_mug()
    centre, offsets, mask = instance_targets(classes, instances, sigma=2.0)
    flipped_centre, flipped_offsets, flipped_mask = instance_targets(classes.flip(-1), instances.flip(-1), sigma=2.0)
    torch.testing.assert_close(flipped_centre, centre.flip(-1))
    torch.testing.assert_close(flipped_mask, mask.flip(-1))
    torch.testing.assert_close(flipped_offsets, offsets.flip(-1) * torch.tensor([1.0, -1.0])[:, None, None])


@pytest.mark.parametrize("head_blocks", [0, 2])
def test_inference_is_deterministic_and_fusion_keeps_the_outputs(head_blocks):
    config = dataclasses.replace(TINY, segmentation_head_blocks=head_blocks)
    torch.manual_seed(3)
    first = PerceptionNetwork(config)
    torch.manual_seed(3)
    second = PerceptionNetwork(config)
    for module in first.modules():  # batch norm statistics as after training, not the identity
        if isinstance(module, torch.nn.BatchNorm2d):
            module.running_mean.uniform_(-0.5, 0.5)
            module.running_var.uniform_(0.5, 2.0)
    second.load_state_dict(first.state_dict())
    first.eval()
    second.eval()
    image, floor = torch.rand(2, 3, 32, 32), floor_inverse_depth(torch.tensor([0.0, 30.0]), intrinsics(32), 32, 32)
    with torch.inference_mode():
        outputs, again = first(image, floor), second(image, floor)
        fused = fused_for_inference(first)(image.contiguous(memory_format=torch.channels_last),
                                           floor.contiguous(memory_format=torch.channels_last))
    for name in outputs:
        assert torch.equal(outputs[name], again[name])
        torch.testing.assert_close(fused[name], outputs[name], atol=1e-4, rtol=1e-4)
    extracted = [[(i.object_class, i.mask.tobytes(), i.score) for i in frame] for frame in extract_instances(outputs)]
    assert extracted == [[(i.object_class, i.mask.tobytes(), i.score) for i in frame]
                         for frame in extract_instances(again)]


@pytest.mark.parametrize(("values", "message"), [
    ({"stage_widths": (8, 16), "stage_blocks": (1, 1, 1)}, "stage_blocks has 3 entries, stage_widths 2"),
    ({"stage_blocks": (1, 0, 1, 1)}, "network.stage_blocks=\\[1, 0, 1, 1\\]: expected positive integers"),
    ({"decoder_widths": (16,)}, "decoder_widths needs 3 entries"),
    ({"classes": 1}, "network.classes=1"),
    ({"initial_depth": 0.0}, "network.initial_depth=0.0: must be positive"),
    ({"segmentation_head_blocks": -1}, "network.segmentation_head_blocks=-1: expected a whole number"),
    ({"input_scale": 3}, "network.input_scale=3: expected a power of two"),
    ({"input_scale": 0}, "network.input_scale=0: expected a power of two"),
    ({"input_scale": 2, "output_scale": 3}, "network.output_scale=3: expected a power of two"),
    ({"space_to_depth": True}, ("network.space_to_depth=true: there are no blocks to read as channels at "
                                "network.input_scale=1")),
    ({"input_scale": 2, "space_to_depth": 1}, "network.space_to_depth=1: expected true or false"),
    ({"input_scale": 2, "output_scale": 4}, ("network.output_scale=4: outputs cannot be finer than the image read "
                                             "\\(network.input_scale=2\\)")),
])
def test_bad_network_configs_fail_in_one_line(values, message):
    with pytest.raises(ConfigError, match=message) as error:
        PerceptionNetworkConfig(**values)
    assert "\n" not in str(error.value)


def test_the_config_round_trips_through_a_plain_dict():
    assert PerceptionNetworkConfig.from_dict(TINY.to_dict()) == TINY


def test_weights_saved_before_head_blocks_existed_still_load():
    """A checkpoint's network config without `segmentation_head_blocks` (the shipped weights')
    builds the network it was saved from, and its state dict loads into it exactly."""
    saved = TINY.to_dict()
    del saved["segmentation_head_blocks"]
    network = PerceptionNetwork(PerceptionNetworkConfig.from_dict(saved))
    network.load_state_dict(PerceptionNetwork(TINY).state_dict(), strict=True)
