"""Every simulator backend of conf/simulator/ keeps the contract of hiprl.sim.interface.Simulator:
its members, same seed same episode, only the asked modalities, failures as results."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.resources import CONF_DIR
from hiprl.runner.build import build_simulator
from hiprl.sim.interface import Simulator
from hiprl.sim.types import Action, AgentPose

#: A scene of each backend config to hold it to the contract with; a new backend joins here.
SCENE_OF_BACKEND = {"kitchen": "FloorPlan5", "house": "house-train-5"}
SIZE = 32
WALK = ("RotateRight", "MoveAhead", "LookDown", "MoveAhead", "OpenObject")


def _backend_config(name: str) -> dict:
    return yaml.safe_load((Path(CONF_DIR) / "simulator" / f"{name}.yaml").read_text())


def _build(name: str, **options):
    return build_simulator(_backend_config(name), SCENE_OF_BACKEND[name], width=SIZE, height=SIZE, **options)


def test_every_backend_config_is_held_to_the_contract():
    configs = {path.stem for path in (Path(CONF_DIR) / "simulator").glob("*.yaml")}
    assert configs == set(SCENE_OF_BACKEND)


@pytest.fixture(params=sorted(SCENE_OF_BACKEND), scope="module")
def backend(request):
    return request.param


def _episode(sim: Simulator, seed: int) -> tuple:
    first = sim.reset(seed, modalities=("rgb", "depth", "segmentation"))
    steps = [sim.step(Action(name), ("rgb", "depth", "segmentation")) for name in WALK]
    return first, [step.observation for step in steps], [step.error for step in steps], sim.metadata()


def _same_episode(a: tuple, b: tuple) -> None:
    (a_first, a_views, a_errors, a_metadata), (b_first, b_views, b_errors, b_metadata) = a, b
    for x, y in zip([a_first, *a_views], [b_first, *b_views], strict=True):
        assert x.pose == y.pose and x.instance_ids == y.instance_ids and x.held_object == y.held_object
        for modality in ("rgb", "depth", "segmentation"):
            assert np.array_equal(getattr(x, modality), getattr(y, modality)), modality
    assert a_errors == b_errors and a_metadata == b_metadata


def test_the_backend_has_the_simulators_members(backend):
    with _build(backend) as sim:
        assert isinstance(sim, Simulator)
        assert (sim.width, sim.height) == (SIZE, SIZE)
        fx, fy, cx, cy = sim.intrinsics
        assert fx == fy and (cx, cy) == (SIZE / 2, SIZE / 2)
        sim.reset(0, modalities=())
        objects = sim.metadata().objects
        assert objects and all(state.iquad_type in sim.vocabulary.classes for state in objects)
        assert sim.layout.cells and all(spec.opening_pose.cell in sim.layout.cells for spec in sim.layout.receptacles)


def test_same_seed_same_episode_whatever_ran_before(backend):
    with _build(backend) as fresh, _build(backend) as used:
        _episode(used, 11)  # another episode first: nothing of it may carry over
        _same_episode(_episode(fresh, 4), _episode(used, 4))


def test_only_the_asked_modalities_are_observed(backend):
    with _build(backend, modalities=["depth"]) as sim:
        default = sim.reset(0)
        assert default.depth.shape == (SIZE, SIZE) and default.rgb is None and default.segmentation is None
        assert all(getattr(sim.reset(0, modalities=()), m) is None for m in ("rgb", "depth", "segmentation"))
        view = sim.observe(("rgb", "segmentation"))
        assert view.rgb.shape == (SIZE, SIZE, 3) and view.rgb.dtype == np.uint8 and view.depth is None
        assert view.segmentation.max() < len(view.instance_ids)


def test_rgb_hires_is_the_same_view_finer_and_changes_nothing_else(backend):
    with _build(backend, hires_scale=2) as sim:
        sim.reset(3, modalities=())
        fine = sim.observe(("rgb_hires",))
        assert fine.rgb_hires.shape == (2 * SIZE, 2 * SIZE, 3) and fine.rgb_hires.dtype == np.uint8
        assert fine.rgb is None and fine.depth is None and sim.observe(("rgb",)).rgb_hires is None
        both = sim.observe(("rgb", "depth", "segmentation", "rgb_hires"))
        # the same view: each 2x2 block of the fine image averages to about the camera's pixel
        pooled = both.rgb_hires.reshape(SIZE, 2, SIZE, 2, 3).mean(axis=(1, 3))
        assert np.abs(pooled - both.rgb).mean() < 8.0
    with _build(backend) as plain:
        plain.reset(3, modalities=())
        alone = plain.observe(("rgb", "depth", "segmentation"))
    for modality in ("rgb", "depth", "segmentation"):
        assert np.array_equal(getattr(both, modality), getattr(alone, modality))


@pytest.mark.parametrize("scale", [0, 1.5, True, 640])
def test_a_bad_hires_scale_fails_before_any_model_is_built(backend, scale):
    with pytest.raises(ValueError, match="hires_scale must be an integer in 1..20"):
        _build(backend, hires_scale=scale)


def test_failures_are_results_and_count_as_steps(backend):
    with _build(backend) as sim:
        sim.reset(0, modalities=())
        for expected, name in enumerate(("LookUp", "LookUp", "LookUp", "Jump", "PutObject"), start=1):
            result = sim.step(Action(name), ())
            assert sim.steps == expected and result.info["steps"] == expected
        assert not result.success and result.error == "nothing held"
        assert sim.step(Action("Jump"), ()).error.startswith("unknown action 'Jump'")
        pose = sim.pose
        assert not sim.teleport(AgentPose(pose.x + 0.1, pose.z, pose.rotation, pose.horizon))
        assert not sim.teleport(AgentPose(pose.x, pose.z, 45, pose.horizon)) and sim.pose == pose
        with pytest.raises(ValueError, match="Action"):
            sim.step("MoveAhead")
        with pytest.raises(ValueError, match="reachable"):
            sim.reset(0, AgentPose(-100.0, -100.0, 0, 0))
