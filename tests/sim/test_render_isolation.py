"""Simulators in one process render independently: closing one leaves the others' frames as they were.

Evaluation workers keep a few simulators built and close the oldest to make room; each has its
own GL context, and a context freed while another is current used to delete that other's GL
objects, so a kept simulator rendered the same pose differently afterwards."""

from __future__ import annotations

import numpy as np

from hiprl.sim.house import HouseSimulator
from hiprl.sim.types import Action

MODALITIES = ("rgb", "depth", "segmentation")


def frames(sim: HouseSimulator) -> list:
    sim.reset(seed=3, modalities=())
    observations = [sim.observe(MODALITIES)]
    for name in ("RotateLeft", "LookDown", "RotateLeft"):
        observations.append(sim.step(Action(name), MODALITIES).observation)
    return observations


def test_closing_a_simulator_leaves_another_ones_rendering_unchanged():
    kept = HouseSimulator("house-unseen-1", width=48, height=48)
    before = frames(kept)
    other = HouseSimulator("house-unseen-2", width=48, height=48)
    frames(other)
    frames(kept)  # the kept simulator's context is current when the other is closed
    other.close()
    after = frames(kept)
    kept.close()
    for a, b in zip(before, after, strict=True):
        assert a.pose == b.pose
        assert np.array_equal(a.rgb, b.rgb) and np.array_equal(a.depth, b.depth)
        assert np.array_equal(a.segmentation, b.segmentation)
    assert any(len(np.unique(o.segmentation)) > 1 for o in before)  # the frames show something
