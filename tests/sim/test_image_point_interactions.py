"""Interactions that name their target by an image point, as AI2-THOR's do: the target is
what the current view shows there."""

import numpy as np
import pytest

from hiprl.sim.kitchen import KitchenSimulator
from hiprl.sim.types import Action


@pytest.fixture(scope="module")
def sim():
    simulator = KitchenSimulator("FloorPlan14", width=64, height=64)
    yield simulator
    simulator.close()


def point_on(observation, object_id):
    """(x, y) in [0, 1] of a pixel the view shows `object_id` at."""
    rows, cols = np.nonzero(observation.segmentation == observation.instance_ids.index(object_id))
    middle = len(rows) // 2
    height, width = observation.segmentation.shape
    return (cols[middle] + 0.5) / width, (rows[middle] + 0.5) / height


def test_a_point_on_an_object_acts_on_it_and_background_on_nothing(sim):
    for seed in range(50):
        observation = sim.reset(seed=seed)
        metadata = sim.metadata()
        reachable = [o for o in metadata.objects if o.visible and o.pickupable]
        if reachable:
            break
    target = reachable[0].object_id
    background = np.argwhere(observation.segmentation == 0)[0]
    nothing = sim.step(Action("PickupObject", point=((background[1] + 0.5) / 64, (background[0] + 0.5) / 64)))
    assert not nothing.success and nothing.error == "no object at that point"
    both = sim.step(Action("PickupObject", target, point=point_on(observation, target)))
    assert not both.success and "not both" in both.error
    assert not sim.step(Action("PickupObject", point=(1.5, 0.5))).success  # outside the image
    picked = sim.step(Action("PickupObject", point=point_on(observation, target)))
    assert picked.success and sim.held_object == target
