"""`perception=learned`: the detector reads RGB and the pose only, lifts instances with its
predicted depth exactly as the GT detector lifts true masks, and refuses bad weights in one
line naming the command that makes good ones."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf
from scipy.ndimage import distance_transform_edt
from synthetic_views import intrinsics, render
from test_networks import perfect_outputs
from test_perception_training import TINY_NETWORK, synthetic_frames, with_hires

from hiprl.artifacts import CheckpointError
from hiprl.ontology import IQUAD_CLASSES
from hiprl.perception import Detector, GroundTruthDetector, iquad_class_of_instance
from hiprl.perception.learned import LearnedDetector, interior_point
from hiprl.perception.training import PerceptionTrainingConfig, train_perception
from hiprl.runner.build import build
from hiprl.sim.types import AgentPose

POSE = AgentPose(0.0, 0.0, rotation=0, horizon=30)
TRAIN_COMMAND = "python -m hiprl mode=perception_train"


@pytest.fixture(scope="module")
def weights(tmp_path_factory):
    """A tiny network fitted to synthetic frames, enough for it to find their objects."""
    config = PerceptionTrainingConfig(epochs=30, batch_size=4, learning_rate=5e-3, final_learning_rate=5e-4,
                                      warmup_steps=0, checkpoint_every=1000, log_every=1000, threads=1,
                                      progress=False, network=TINY_NETWORK)
    run = tmp_path_factory.mktemp("perception")
    return train_perception(config, synthetic_frames(8), synthetic_frames(2, seed=1), run).weights


def rgb_of(frame: dict[str, torch.Tensor], modality: str = "rgb") -> np.ndarray:
    return (frame[modality].permute(1, 2, 0).numpy() * 255).round().astype(np.uint8)


class RgbAndPoseOnly:
    """An observation that fails the test when anything but its image and pose is read."""

    def __init__(self, rgb: np.ndarray, pose: AgentPose):
        self._rgb, self._pose = rgb, pose

    @property
    def rgb(self) -> np.ndarray:
        return self._rgb

    @property
    def pose(self) -> AgentPose:
        return self._pose

    def __getattr__(self, name: str):
        raise AssertionError(f"the learned detector read observation.{name}")


def test_it_detects_from_rgb_and_pose_alone(weights):
    detector = LearnedDetector(checkpoint=str(weights), image_size=[32, 32], min_score=0.05)
    assert isinstance(detector, Detector) and detector.modalities == ("rgb",)
    observation = RgbAndPoseOnly(rgb_of(synthetic_frames(1, seed=5)[0]), POSE)
    detections = detector.detect(observation, intrinsics(32))
    assert {d.object_class for d in detections} >= {"Cabinet"}
    assert all(d.instance_id is None and 0.05 <= d.score <= 1.0 and d.pixels >= 4 for d in detections)
    assert all(d.object_class in IQUAD_CLASSES[1:] for d in detections)
    depth = detector.depth(observation, intrinsics(32))
    assert depth.shape == (32, 32) and depth.dtype == np.float32 and (depth > 0).all()
    again = detector.detect(observation, intrinsics(32))
    assert [(d.object_class, d.box, d.score) for d in again] == [(d.object_class, d.box, d.score) for d in detections]


@pytest.fixture(scope="module")
def hires_weights(tmp_path_factory):
    """A tiny network that reads rgb_hires at twice the masks' size, fitted to synthetic frames."""
    config = PerceptionTrainingConfig(epochs=30, batch_size=4, learning_rate=5e-3, final_learning_rate=5e-4,
                                      warmup_steps=0, checkpoint_every=1000, log_every=1000, threads=1,
                                      progress=False, network=dataclasses.replace(TINY_NETWORK, input_scale=2))
    run = tmp_path_factory.mktemp("perception_hires")
    return train_perception(config, with_hires(synthetic_frames(8)), with_hires(synthetic_frames(2, seed=1)),
                            run).weights


class HiresAndPoseOnly(RgbAndPoseOnly):
    """An observation with `rgb_hires` and the pose: reading its `rgb` is None, as a simulator
    leaves a modality it was not asked for; anything else fails the test."""

    def __init__(self, rgb_hires: np.ndarray, pose: AgentPose):
        super().__init__(None, pose)
        self._rgb_hires = rgb_hires

    @property
    def rgb_hires(self) -> np.ndarray:
        return self._rgb_hires


def test_weights_for_finer_images_ask_for_rgb_hires_alone_and_detect_from_it(hires_weights):
    detector = LearnedDetector(checkpoint=str(hires_weights), image_size=[32, 32], hires_scale=2, min_score=0.05)
    assert detector.modalities == detector.depth_modalities == ("rgb_hires",)
    frame = with_hires(synthetic_frames(1, seed=5))[0]
    observation = HiresAndPoseOnly(rgb_of(frame, "rgb_hires"), POSE)
    detections = detector.detect(observation, intrinsics(32))
    assert {d.object_class for d in detections} >= {"Cabinet"}
    assert detector.depth(observation, intrinsics(32)).shape == (32, 32)
    # colours are read from the fine image's blocks, the camera's size: each block here is one pixel
    rgb = rgb_of(frame)
    assert np.array_equal(detector._rgb_at_outputs(observation), rgb)
    with pytest.raises(CheckpointError, match="reads rgb_hires at 2x the camera's size, the simulator renders it "
                                              "at 4x: set simulator.hires_scale=2"):
        LearnedDetector(checkpoint=str(hires_weights), image_size=[32, 32], hires_scale=4)


def test_receptacles_can_need_more_pixels_than_small_objects(weights):
    """`min_receptacle_pixels` drops receptacles smaller than it and leaves small objects to
    `min_pixels`; below `min_pixels` it is refused."""
    observation = RgbAndPoseOnly(rgb_of(synthetic_frames(1, seed=5)[0]), POSE)
    every = LearnedDetector(checkpoint=str(weights), image_size=[32, 32], min_score=0.05,
                            min_receptacle_pixels=None).detect(observation, intrinsics(32))
    receptacle_sizes = sorted(d.pixels for d in every if d.is_receptacle)
    assert receptacle_sizes, "the tiny network finds the synthetic cabinet"
    bar = receptacle_sizes[-1] + 1  # more than any receptacle seen has
    fewer = LearnedDetector(checkpoint=str(weights), image_size=[32, 32], min_score=0.05,
                            min_receptacle_pixels=bar).detect(observation, intrinsics(32))
    assert not any(d.is_receptacle for d in fewer)
    assert [d.box for d in fewer] == [d.box for d in every if not d.is_receptacle]
    with pytest.raises(ValueError, match="min_receptacle_pixels must be at least min_pixels"):
        LearnedDetector(checkpoint=str(weights), min_pixels=8, min_receptacle_pixels=4)


def test_receptacles_can_have_their_own_score_floor(weights):
    """`min_receptacle_score` keeps or drops receptacles by their score and leaves small objects
    to `min_score`; outside 0..1 it is refused."""
    observation = RgbAndPoseOnly(rgb_of(synthetic_frames(1, seed=5)[0]), POSE)
    every = LearnedDetector(checkpoint=str(weights), image_size=[32, 32], min_score=0.0,
                            min_receptacle_pixels=None).detect(observation, intrinsics(32))
    assert any(d.is_receptacle for d in every) and any(not d.is_receptacle for d in every)
    top_receptacle = max(d.score for d in every if d.is_receptacle)
    strict = LearnedDetector(checkpoint=str(weights), image_size=[32, 32], min_score=0.0,
                             min_receptacle_pixels=None, min_receptacle_score=top_receptacle + 1e-6)
    detections = strict.detect(observation, intrinsics(32))
    assert not any(d.is_receptacle for d in detections)
    assert [d.box for d in detections] == [d.box for d in every if not d.is_receptacle]
    with pytest.raises(ValueError, match="min_receptacle_score must be in 0..1"):
        LearnedDetector(checkpoint=str(weights), min_receptacle_score=1.5)


def test_an_observation_without_rgb_or_of_another_size_is_a_clear_error(weights):
    detector = LearnedDetector(checkpoint=str(weights))
    observation = render({}, POSE, size=32)  # depth and masks, no RGB
    with pytest.raises(ValueError, match="needs an observation with rgb"):
        detector.detect(observation, intrinsics(32))
    observation.rgb = np.zeros((64, 64, 3), dtype=np.uint8)
    with pytest.raises(ValueError, match=r"weights are for 32x32 RGB images, got an image of shape \(64, 64, 3\)"):
        detector.detect(observation, intrinsics(64))


class PerfectNetwork(torch.nn.Module):
    """Outputs that reproduce one rendered view's true classes, instances and depth."""

    def __init__(self, observation):
        super().__init__()
        names = [iquad_class_of_instance(i) if i else None for i in observation.instance_ids]
        to_class = torch.tensor([IQUAD_CLASSES.index(name) if name else 0 for name in names])
        instances = torch.from_numpy(observation.segmentation.astype(np.int64))
        self.outputs = perfect_outputs(to_class[instances], instances)
        self.outputs["log_depth"] = torch.from_numpy(np.log(observation.depth))[None, None]

    def forward(self, rgb, floor):
        return self.outputs


def test_boxes_land_where_the_depth_puts_them(weights):
    scene = {"CounterTop|+00.00|+00.90|+02.00": ((-1.0, 0.0, 1.7), (1.0, 0.9, 2.3)),
             "Cabinet|-00.50|+00.40|+01.60": ((-0.9, 0.0, 1.6), (-0.1, 0.8, 1.7)),
             "Cabinet|+00.40|+00.40|+01.60": ((-0.1, 0.0, 1.6), (0.7, 0.8, 1.7)),
             "Mug|1": ((0.1, 0.9, 1.85), (0.4, 1.2, 2.1))}
    observation = render(scene, POSE, size=32)
    observation.rgb = np.zeros((32, 32, 3), dtype=np.uint8)
    detector = LearnedDetector(checkpoint=str(weights), min_score=0.0)
    detector.network = PerfectNetwork(observation)
    learned = sorted(detector.detect(observation, intrinsics(32)), key=lambda d: (d.object_class, d.box.min))
    truth = sorted(GroundTruthDetector().detect(observation, intrinsics(32)), key=lambda d: (d.object_class, d.box.min))
    assert [d.object_class for d in truth] == ["Cabinet", "Cabinet", "Mug", "TableTop"]
    assert [(d.object_class, d.pixels) for d in learned] == [(d.object_class, d.pixels) for d in truth]
    for mine, true in zip(learned, truth, strict=True):  # the same pixels at the same depth, up to float32
        np.testing.assert_allclose(mine.box.min, true.box.min, atol=1e-5)
        np.testing.assert_allclose(mine.box.max, true.box.max, atol=1e-5)
    np.testing.assert_allclose(detector.depth(observation, intrinsics(32)), observation.depth, rtol=1e-6)


@pytest.fixture(scope="module")
def finer_weights(tmp_path_factory):
    """A tiny network that reads rgb_hires and predicts masks and depth at its size, twice the
    camera's, fitted to synthetic frames rendered at that size."""
    network = dataclasses.replace(TINY_NETWORK, input_scale=2, output_scale=2, space_to_depth=True)
    config = PerceptionTrainingConfig(epochs=30, batch_size=4, learning_rate=5e-3, final_learning_rate=5e-4,
                                      warmup_steps=0, checkpoint_every=1000, log_every=1000, threads=1,
                                      progress=False, network=network, centre_sigma=4.0)
    run = tmp_path_factory.mktemp("perception_finer")
    return train_perception(config, synthetic_frames(8, size=64), synthetic_frames(2, size=64, seed=1), run).weights


def test_weights_with_finer_outputs_detect_from_rgb_hires_and_give_the_camera_its_depth(finer_weights):
    detector = LearnedDetector(checkpoint=str(finer_weights), image_size=[32, 32], hires_scale=2, min_score=0.05)
    assert detector.modalities == ("rgb_hires",) and detector.output_size == (64, 64)
    observation = HiresAndPoseOnly(rgb_of(synthetic_frames(1, size=64, seed=5)[0]), POSE)
    detections = detector.detect(observation, intrinsics(32))
    assert {d.object_class for d in detections} >= {"Cabinet"}
    assert all(d.pixels >= 4 * 4 for d in detections)  # min_pixels is in the camera's pixels
    assert detector.depth(observation, intrinsics(32)).shape == (32, 32)


def test_finer_outputs_lift_masks_at_their_size_where_the_depth_puts_them(finer_weights):
    """Perfect outputs at twice the camera's size give the GT detector's boxes at that size, and
    the camera's depth is their depth averaged over each camera pixel's block."""
    scene = {"CounterTop|+00.00|+00.90|+02.00": ((-1.0, 0.0, 1.7), (1.0, 0.9, 2.3)),
             "Cabinet|-00.50|+00.40|+01.60": ((-0.9, 0.0, 1.6), (-0.1, 0.8, 1.7)),
             "Mug|1": ((0.1, 0.9, 1.85), (0.4, 1.2, 2.1))}
    fine = render(scene, POSE, size=64)
    fine.rgb_hires = np.zeros((64, 64, 3), dtype=np.uint8)
    detector = LearnedDetector(checkpoint=str(finer_weights), image_size=[32, 32], min_score=0.0)
    detector.network = PerfectNetwork(fine)
    learned = sorted(detector.detect(fine, intrinsics(32)), key=lambda d: (d.object_class, d.box.min))
    truth = sorted(GroundTruthDetector(min_pixels=16).detect(fine, intrinsics(64)),
                   key=lambda d: (d.object_class, d.box.min))
    assert [d.object_class for d in truth] == ["Cabinet", "Mug", "TableTop"]
    assert [(d.object_class, d.pixels) for d in learned] == [(d.object_class, d.pixels) for d in truth]
    for mine, true in zip(learned, truth, strict=True):
        np.testing.assert_allclose(mine.box.min, true.box.min, atol=1e-5)
        np.testing.assert_allclose(mine.box.max, true.box.max, atol=1e-5)
    blocks = fine.depth.reshape(32, 2, 32, 2).mean(axis=(1, 3))
    np.testing.assert_allclose(detector.depth(fine, intrinsics(32)), blocks, rtol=1e-6)


def _write(path, contents):
    torch.save(contents, path)
    return str(path)


def test_bad_weights_fail_at_construction_in_one_line(weights, tmp_path):
    good = torch.load(weights, weights_only=True)
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(b"not a torch file")
    cases = {
        str(tmp_path / "missing.pt"): "no perception weights at",
        str(corrupt): "cannot read perception weights",
        _write(tmp_path / "other.pt", {**good, "format": "hiprl-meta-controller/1"}): "is not a hiprl-perception/1",
        _write(tmp_path / "classes.pt", {**good, "classes": ["Background", "Mug"]}): "trained for the classes",
        _write(tmp_path / "layers.pt", {**good, "state_dict": {}}): "does not hold a loadable perception network",
        _write(tmp_path / "size.pt", {k: v for k, v in good.items() if k != "image_size"}): "does not say the image size",
    }
    for path, message in cases.items():
        with pytest.raises(CheckpointError, match=message) as error:
            LearnedDetector(path)
        assert "\n" not in str(error.value) and TRAIN_COMMAND in str(error.value)
    with pytest.raises(CheckpointError, match="trained on 32x32 images, not 64x64") as error:
        LearnedDetector(checkpoint=str(weights), image_size=[64, 64])
    assert TRAIN_COMMAND in str(error.value)


def test_the_config_builds_it_and_missing_weights_stop_the_build(weights, tmp_path):
    node = {"_target_": "hiprl.perception.learned.LearnedDetector", "checkpoint": str(weights), "image_size": [32, 32]}
    assert isinstance(build(OmegaConf.create(node)), LearnedDetector)
    with pytest.raises(CheckpointError, match="no perception weights at"):
        build(OmegaConf.create({**node, "checkpoint": str(tmp_path / "missing.pt")}))


class ModalityRecorder:
    """A kitchen that keeps every set of modalities the agent asks it to render."""

    def __init__(self, sim):
        self.sim, self.asked = sim, []

    def reset(self, seed, pose=None, modalities=None):
        self.asked.append(tuple(self.sim.modalities if modalities is None else modalities))
        return self.sim.reset(seed, pose, modalities)

    def step(self, action, modalities=None):
        self.asked.append(tuple(self.sim.modalities if modalities is None else modalities))
        return self.sim.step(action, modalities)

    def observe(self, modalities=None):
        self.asked.append(tuple(self.sim.modalities if modalities is None else modalities))
        return self.sim.observe(modalities)

    def __getattr__(self, name):
        return getattr(self.sim, name)


def test_the_learned_agent_asks_the_simulator_for_rgb_alone(weights):
    """Planner Only on perception=learned and the mapped Navigator: every render is RGB."""
    from hiprl.controllers import NavigationConfig, PlannerOnlyAgent
    from hiprl.sim.kitchen import KitchenSimulator
    from hiprl.tasks import VSPEpisode

    with KitchenSimulator("FloorPlan14", width=32, height=32) as sim:
        recorder = ModalityRecorder(sim)
        agent = PlannerOnlyAgent(perception=LearnedDetector(checkpoint=str(weights), image_size=[32, 32]),
                                 navigation=NavigationConfig(mode="mapped"), max_steps=40)
        agent.run_episode(recorder, None, VSPEpisode("FloorPlan14", 6, "Put a potato in the microwave.", "Potato",
                                                     "Microwave"))
    rendered = set().union(*recorder.asked)
    assert rendered == {"rgb"}, recorder.asked


def test_the_shipped_weights_load_for_the_default_simulator_and_see_a_kitchen(compose_app):
    """perception=learned on the embedded defaults: the packaged weights, 64x64, and in a
    training room's first view they find the counter, with depths where the room is."""
    from hiprl.sim.kitchen import KitchenSimulator

    detector = build(compose_app("perception=learned").perception)
    assert isinstance(detector, LearnedDetector) and detector.image_size == (64, 64)
    with KitchenSimulator("FloorPlan14", width=64, height=64) as sim:
        observation = sim.reset(seed=0, modalities=("rgb", "depth"))
        detections = detector.detect(observation, sim.intrinsics)
        depth = detector.depth(observation, sim.intrinsics)
    assert detections and all(d.point is not None for d in detections)
    valid = np.isfinite(observation.depth) & (observation.depth > 0)
    assert np.median(np.abs(depth[valid] - observation.depth[valid]) / observation.depth[valid]) < 0.3


def depth_of(box) -> float:
    """How far ahead the box's middle is: the camera stands at z=0 looking along +z (POSE),
    so scaling every depth scales this too."""
    return (box.min[2] + box.max[2]) / 2


class ScaledDepth:
    """A depth estimator that sees everything `factor` times as far as the sensor does."""

    depth_modalities = ("depth",)
    depth_relative_error = 0.0

    def __init__(self, factor: float):
        self.factor = factor

    def depth(self, observation, intrinsics):
        return observation.depth * self.factor


def test_learned_masks_with_sensor_depth_lift_with_the_sensor(weights):
    """perception=learned_masks: the network's masks, lifted with the depth camera's depth,
    which also maps free space; the simulator is asked for depth as well as RGB."""
    from hiprl.perception import SensorDepth, depth_estimator_of

    scene = {"CounterTop|+00.00|+00.90|+02.00": ((-1.0, 0.0, 1.7), (1.0, 0.9, 2.3)),
             "Mug|1": ((0.1, 0.9, 1.85), (0.4, 1.2, 2.1))}
    observation = render(scene, POSE, size=32)
    observation.rgb = np.zeros((32, 32, 3), dtype=np.uint8)
    own = LearnedDetector(checkpoint=str(weights), min_score=0.0)
    own.network = PerfectNetwork(observation)
    far = LearnedDetector(checkpoint=str(weights), min_score=0.0, depth_estimator=ScaledDepth(2.0))
    far.network = PerfectNetwork(observation)
    near, distant = (sorted(d.detect(observation, intrinsics(32)), key=lambda d: d.object_class) for d in (own, far))
    assert [d.object_class for d in distant] == [d.object_class for d in near] == ["Mug", "TableTop"]
    for mine, base in zip(distant, near, strict=True):  # the same pixels, twice as far from the camera
        assert mine.pixels == base.pixels and mine.point == base.point
        assert depth_of(mine.box) == pytest.approx(2 * depth_of(base.box), rel=1e-4)
    sensor = LearnedDetector(checkpoint=str(weights), depth_estimator=SensorDepth())
    assert sensor.modalities == ("rgb", "depth")
    assert isinstance(depth_estimator_of(sensor), SensorDepth) and depth_estimator_of(own) is own


def test_gt_masks_with_learned_depth_keep_the_ids_and_lift_with_the_network(weights):
    """perception=learned_depth: the simulator's masks and ids, lifted with the network's
    depth (here a perfect one, so the boxes are GT's), which also maps free space."""
    from hiprl.perception import depth_estimator_of

    scene = {"CounterTop|+00.00|+00.90|+02.00": ((-1.0, 0.0, 1.7), (1.0, 0.9, 2.3)),
             "Mug|1": ((0.1, 0.9, 1.85), (0.4, 1.2, 2.1))}
    observation = render(scene, POSE, size=32)
    observation.rgb = np.zeros((32, 32, 3), dtype=np.uint8)
    network = LearnedDetector(checkpoint=str(weights))
    network.network = PerfectNetwork(observation)
    detector = GroundTruthDetector(depth_estimator=network)
    assert detector.modalities == ("segmentation", "rgb")
    assert depth_estimator_of(detector) is network
    truth = {d.instance_id: d for d in GroundTruthDetector().detect(observation, intrinsics(32))}
    mine = {d.instance_id: d for d in detector.detect(observation, intrinsics(32))}
    assert set(mine) == set(truth) == {"CounterTop|+00.00|+00.90|+02.00", "Mug|1"}
    for instance_id, detection in mine.items():
        np.testing.assert_allclose(detection.box.min, truth[instance_id].box.min, atol=1e-5)
    far = GroundTruthDetector(depth_estimator=ScaledDepth(2.0)).detect(observation, intrinsics(32))
    assert {d.instance_id: depth_of(d.box) for d in far} == pytest.approx(
        {i: 2 * depth_of(d.box) for i, d in truth.items()}, rel=1e-4)


@pytest.mark.parametrize("choice", ["learned_masks", "learned_depth"])
def test_the_two_halves_of_learned_perception_are_config_choices(choice, compose_app):
    from hiprl.perception import SensorDepth, depth_estimator_of
    from hiprl.runner.app import check_command_line

    check_command_line([f"perception={choice}", "task=iqa"])  # composes and validates
    detector = build(compose_app(f"perception={choice}").perception)
    if choice == "learned_masks":
        assert isinstance(detector, LearnedDetector) and isinstance(depth_estimator_of(detector), SensorDepth)
    else:
        assert isinstance(detector, GroundTruthDetector)
        assert isinstance(depth_estimator_of(detector), LearnedDetector)


def test_an_interaction_point_stays_on_the_deepest_part_of_a_predicted_mask():
    # Two doors joined by a thin bridge (a mask run across the gap between them): the mask's mean
    # falls on the bridge, which an image-point interaction would resolve to whatever is there.
    mask = np.zeros((16, 16), dtype=bool)
    mask[2:14, 1:6] = True  # the larger door
    mask[4:10, 11:15] = True  # the smaller one
    mask[7, 6:11] = True  # the bridge
    x, y = interior_point(mask)
    row, col = int(y * 16), int(x * 16)
    assert mask[row, col] and 1 < col < 5 and 3 < row < 12  # well inside the larger door
    # A plain blob is named at its centre.
    blob = np.zeros((16, 16), dtype=bool)
    blob[4:11, 4:11] = True
    assert interior_point(blob) == (7.5 / 16, 7.5 / 16)


def test_the_interaction_point_is_the_one_the_whole_image_gives():
    """interior_point measures distances inside the mask's bounding box only; that must pick the
    pixel the distances over the whole (padded) image pick, at the image's edges too."""
    def over_whole_image(mask):
        depth_inside = distance_transform_edt(np.pad(mask, 1))[1:-1, 1:-1]
        rows, cols = np.nonzero(depth_inside == depth_inside.max())
        all_rows, all_cols = np.nonzero(mask)
        nearest = int(np.argmin((rows - all_rows.mean()) ** 2 + (cols - all_cols.mean()) ** 2))
        return (cols[nearest] + 0.5) / mask.shape[1], (rows[nearest] + 0.5) / mask.shape[0]

    rng = np.random.default_rng(0)
    for _ in range(300):
        mask = np.zeros((24, 32), dtype=bool)
        for _ in range(rng.integers(1, 4)):  # one to three rectangles, some touching the edges
            r0, c0 = rng.integers(0, 24), rng.integers(0, 32)
            mask[r0:r0 + rng.integers(1, 12), c0:c0 + rng.integers(1, 16)] = True
        mask &= rng.random(mask.shape) > 0.1  # with holes
        if mask.any():
            assert interior_point(mask) == over_whole_image(mask)


@pytest.mark.parametrize(("overrides", "floor"), [
    (["task=iqa", "perception=learned"], 0.4),
    (["task=iqa", "perception=learned_masks"], 0.4),
    (["task=vsp", "perception=learned"], 0.2),
    (["task=eqa", "perception=learned"], 0.2),
    (["task=iqa", "perception=learned", "perception.min_score=0.3"], 0.3),
    (["+experiment/paper_jobs=iqa/unseen_hiprl_learned"], 0.4),
])
def test_the_score_floor_is_the_tasks_own_and_the_command_line_still_wins(compose_app, overrides, floor):
    # IQA counts every record, so a stray detection is a wrong answer: its floor is higher
    # (conf/perception_for_task/); a value on the command line is applied after it.
    assert compose_app(*overrides).perception.min_score == floor
