"""The room layouts and spawning: pure data, every room."""

from __future__ import annotations

import numpy as np
import pytest

from hiprl.ontology import SMALL_OBJECT_CLASSES, can_contain
from hiprl.sim.layout import HEAD_HEIGHT, MIN_CLEARANCE, SCENES, TEST_SCENES, TRAIN_SCENES, load_layout
from hiprl.sim.spawn import MAX_PER_CLASS, spawn_objects, start_pose


@pytest.fixture(scope="module")
def layouts():
    return {scene: load_layout(scene) for scene in SCENES}


def test_scenes_and_iquad_split():
    assert SCENES == tuple(f"FloorPlan{i}" for i in range(1, 31))
    assert TEST_SCENES == ("FloorPlan1", "FloorPlan2", "FloorPlan3", "FloorPlan4", "FloorPlan5")
    assert set(TRAIN_SCENES) | set(TEST_SCENES) == set(SCENES) and not set(TRAIN_SCENES) & set(TEST_SCENES)


def test_unknown_room_names_it_and_the_valid_ones():
    with pytest.raises(ValueError, match="'FloorPlan31'.*FloorPlan1..FloorPlan30"):
        load_layout("FloorPlan31")


def _components(cells):
    left, count = set(cells), 0
    while left:
        stack = [left.pop()]
        count += 1
        while stack:
            x, z = stack.pop()
            for n in ((x + 1, z), (x - 1, z), (x, z + 1), (x, z - 1)):
                if n in left:
                    left.remove(n)
                    stack.append(n)
    return count


@pytest.mark.parametrize("scene", SCENES)
def test_room_layout(layouts, scene):
    layout = layouts[scene]
    # one 4-connected floor: every reachable cell is reachable from any start
    assert _components(layout.cells) == 1
    assert 10 <= len(layout.receptacles) <= 52
    kinds = {r.object_type for r in layout.receptacles}
    assert {"Fridge", "Microwave", "Sink", "CounterTop", "StoveBurner", "GarbageCan", "Cabinet"} <= kinds
    ids = [r.object_id for r in layout.receptacles]
    assert len(ids) == len(set(ids))
    for r in layout.receptacles:
        lo, hi = np.array(r.box_min), np.array(r.box_max)
        assert (hi > lo).all()
        # every opening pose stands on the reachable floor
        assert r.opening_pose.cell in layout.cells, r.object_id
        assert r.capacity == len(r.slots) and (r.capacity > 0) == (r.object_type != "StoveBurner")
        if lo[1] < HEAD_HEIGHT:  # furniture below head height keeps off the reachable cells
            gap = np.maximum(np.maximum(lo[[0, 2]] - layout.floor, layout.floor - hi[[0, 2]]), 0).max(axis=1)
            assert gap.min() >= MIN_CLEARANCE - 1e-6, r.object_id


def test_spawn_is_seeded_and_fills_compatible_free_slots(layouts):
    layout = layouts["FloorPlan1"]
    assert spawn_objects(layout, 3) == spawn_objects(layout, 3)
    assert spawn_objects(layout, 3) != spawn_objects(layout, 4)
    counts = np.zeros((200, len(SMALL_OBJECT_CLASSES)), dtype=int)
    for seed in range(200):
        taken = set()
        for obj in spawn_objects(layout, seed):
            receptacle = layout.receptacle(obj.parent)
            assert can_contain(receptacle.object_type, obj.object_type)
            assert (obj.parent, obj.slot) not in taken
            taken.add((obj.parent, obj.slot))
            counts[seed, SMALL_OBJECT_CLASSES.index(obj.object_type)] += 1
    assert counts.min() == 0 and counts.max() == MAX_PER_CLASS
    assert set(np.unique(counts)) == {0, 1, 2, 3}


def test_start_pose_is_reachable_and_seeded(layouts):
    layout = layouts["FloorPlan7"]
    poses = {start_pose(layout, seed) for seed in range(50)}
    assert len(poses) > 10
    assert all(p.cell in layout.cells and p.horizon == 0 and p.rotation in (0, 90, 180, 270) for p in poses)
    with pytest.raises(ValueError, match="seed"):
        spawn_objects(layout, -1)
