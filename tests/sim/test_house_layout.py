"""The generated houses: pure data, seeded; rooms, doorways, objects, reachable floor, distances,
door frames and receptacles."""

from __future__ import annotations

import dataclasses
import hashlib
from collections import deque

import numpy as np
import pytest

from hiprl.sim import house_layout
from hiprl.sim.house_layout import (
    CLASS_COLOURS,
    COLOURS,
    DOOR_FRAME_WIDTH,
    DOOR_WIDTH,
    EQA_START_ACTIONS,
    FLOOR_CLEARANCE,
    HIGHEST_TOP,
    HOUSE_SPLITS,
    MAX_ROOMS,
    MIN_ROOMS,
    OBJECT_CLASSES,
    ON_WALL_GAP,
    ROOM_FURNITURE,
    ROOM_TYPES,
    SUPPORT_CHANCES,
    THINGS_ON_FURNITURE,
    WALL_THICKNESS,
    door_frame_parts,
    generate_house,
    load_house,
    path_length,
    start_pose_near,
    viewing_poses,
)
from hiprl.sim.layout import DIRECTIONS, connected_components  # the kitchens' own flood fill
from hiprl.sim.types import CAMERA_HEIGHT, GRID_SIZE, HORIZONS, AgentPose

SAMPLE = range(30)  # the first 30 training houses hold every room count from 2 to 8
#: sha256 (first 16 hex digits) of the reprs of (objects, reachable cells, doorways, rooms) of a few
#: houses, as generated before doorways were framed and receptacles listed, which changed neither
#: (the objects digested as their fields up to `facing`, since things on furniture came with two
#: fields more; the floor's objects alone are digested now)
BEFORE_FRAMES: dict[str, tuple[str, str, str, str]] = {
    "house-train-0": ("b22162288f45f449", "a46d0b5bc31d6dcd", "81e447a8f793dc65", "5c7a72f8ee6348f5"),
    "house-train-7": ("8f7750d32df77f0b", "c02d487127435c9b", "c03ad2be0b6f508a", "f16b838eee28891e"),
    "house-train-12": ("9e68325a6fe2a0dc", "f5c41199864a30c0", "6c1066b7211e00e8", "8967bf9665aebbde"),
    "house-unseen-3": ("785ba68b8466be77", "334162827d083844", "7835387fd4c69927", "b851b5b992e134b9"),
}


@pytest.fixture(scope="module")
def houses():
    return [generate_house(index) for index in SAMPLE]


def test_splits_are_eqa_v1s():
    assert HOUSE_SPLITS == {"train": 648, "unseen": 68}
    assert load_house("house-unseen-67").scene == "house-unseen-67"
    assert generate_house(0, "unseen").rooms != generate_house(0, "train").rooms


def test_same_index_same_house():
    fresh = house_layout._generate.__wrapped__("train", 7)  # not the cached one
    cached = generate_house(7)
    assert fresh is not cached
    assert (fresh.rooms, fresh.doorways, fresh.objects, fresh.receptacles) == (
        cached.rooms, cached.doorways, cached.objects, cached.receptacles)
    assert np.array_equal(fresh.floor, cached.floor)
    assert generate_house(8).objects != cached.objects


@pytest.mark.parametrize("call, message", [
    (lambda: generate_house(648), r"unknown house index 648 in split 'train': its houses are 0..647"),
    (lambda: generate_house(-1, "unseen"), r"unknown house index -1 in split 'unseen': its houses are 0..67"),
    (lambda: generate_house(0, "test"), r"unknown house split 'test'; choose one of train, unseen"),
    (lambda: load_house("FloorPlan1"), r"unknown house 'FloorPlan1'; houses are named house-<split>-<index>"),
    (lambda: load_house("house-train-9999"), r"unknown house index 9999"),
])
def test_bad_input_is_one_clear_line(call, message):
    with pytest.raises(ValueError, match=message) as error:
        call()
    assert "\n" not in str(error.value)


def _one_piece(cells: set) -> bool:
    return len(connected_components(cells)) == 1


def test_room_counts_and_types(houses):
    counts = {len(h.rooms) for h in houses}
    assert counts == set(range(MIN_ROOMS, MAX_ROOMS + 1))
    for house in houses:
        types = [room.room_type for room in house.rooms]
        assert set(types) <= set(ROOM_TYPES) and {"living room", "kitchen"} <= set(types)
        # the rooms tile the house's rectangle
        x0, z0, x1, z1 = house.bounds
        assert sum((r.bounds[2] - r.bounds[0]) * (r.bounds[3] - r.bounds[1]) for r in house.rooms) == pytest.approx(
            (x1 - x0) * (z1 - z0))


def test_every_room_is_reachable_through_doorways(houses):
    for house in houses:
        assert _one_piece(set(house.cells)), house.scene
        for room in house.rooms:
            assert any(room.contains(x, z) for x, z in house.floor), room.room_id
        for door in house.doorways:
            a, b = (house.room(room_id) for room_id in door.rooms)
            assert set(door.cells) <= house.cells
            dx, dz = DIRECTIONS[door.heading]
            x, z = door.cells[1]
            # one step back is in the first room, one step on in the second
            assert a.contains((x - dx) * GRID_SIZE, (z - dz) * GRID_SIZE)
            assert b.contains((x + dx) * GRID_SIZE, (z + dz) * GRID_SIZE)
        # without the doorway cells the rooms fall apart
        walls = set(house.cells) - {cell for door in house.doorways for cell in door.cells}
        assert not _one_piece(walls)


def test_objects_classes_colours_and_rooms(houses):
    for house in houses:
        ids = [obj.object_id for obj in house.objects]
        assert len(ids) == len(set(ids))
        for obj in house.objects:
            room = house.room(obj.room)
            assert obj.object_type in OBJECT_CLASSES and obj.colour in COLOURS
            assert obj.colour in CLASS_COLOURS[obj.object_type]
            lo, hi = np.array(obj.box_min), np.array(obj.box_max)
            assert (hi > lo).all() and room.contains(lo[0], lo[2]) and room.contains(hi[0], hi[2])
            if obj.support is None:
                assert obj.object_type in {entry[0] for entry in ROOM_FURNITURE[room.room_type]}
                assert lo[1] == pytest.approx(0.0, abs=1e-9) and not obj.mounted


def test_things_stand_on_furniture_or_hang_over_it(houses):
    """A thing on furniture stands on its top or hangs on the wall over it, inside its footprint,
    one at most a piece; the furniture stands on the floor of the same room."""
    kinds = set()
    for house in houses:
        things = [obj for obj in house.objects if obj.support is not None]
        assert house.objects[len(house.objects) - len(things):] == tuple(things)  # listed after the floor's
        assert len({obj.support for obj in things}) == len(things)
        for obj in things:
            support = house.object(obj.support)
            assert obj.object_type in THINGS_ON_FURNITURE and support.support is None
            assert obj.room == support.room and obj.facing == support.facing
            assert SUPPORT_CHANCES[support.object_type][obj.mounted] > 0
            lo, hi, below_lo, below_hi = map(np.array, (obj.box_min, obj.box_max, support.box_min, support.box_max))
            assert (lo[[0, 2]] >= below_lo[[0, 2]] - 1e-6).all() and (hi[[0, 2]] <= below_hi[[0, 2]] + 1e-6).all()
            height = lo[1] - below_hi[1]
            if obj.mounted:
                assert ON_WALL_GAP[0] - 1e-6 <= height <= ON_WALL_GAP[1] + 1e-6 and hi[1] <= HIGHEST_TOP
            else:
                assert height == pytest.approx(0.0, abs=1e-9)
            kinds.add((obj.object_type, obj.mounted))
    assert kinds == {(cls, mounted) for cls in THINGS_ON_FURNITURE for mounted in (False, True)}


def test_every_thing_on_furniture_is_seen_from_its_room(houses):
    for house in houses[:10]:
        for obj in house.objects:
            if obj.support is not None:
                assert viewing_poses(house, obj.object_id), (house.scene, obj.object_id)


def test_objects_keep_off_the_reachable_floor_and_each_other(houses):
    for house in houses:
        boxes = np.array([obj.box_min + obj.box_max for obj in house.objects])
        gap = np.maximum(np.maximum(boxes[None, :, [0, 2]] - house.floor[:, None], house.floor[:, None] - boxes[None, :, [3, 5]]), 0)
        assert np.hypot(gap[..., 0], gap[..., 1]).min() >= FLOOR_CLEARANCE - 1e-6, house.scene
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:  # no two boxes share a point inside both (a thing on furniture touches its top)
                assert not (a[:3] < b[3:]).all() or not (b[:3] < a[3:]).all(), house.scene


def test_houses_hold_what_eqa_asks_about(houses):
    classes = {obj.object_type for house in houses for obj in house.objects}
    assert {"sofa", "bed", "refrigerator", "toilet", "table", "television", "ottoman"} <= classes
    assert len({obj.colour for house in houses for obj in house.objects}) == len(COLOURS)
    assert np.mean([len(h.objects) for h in houses]) > 10


def _forward_distance(layout, start: AgentPose, goals: set) -> int:
    """Breadth-first over the actions themselves (MoveAhead, turns, LookUp/LookDown)."""
    frontier, seen = deque([(start, 0)]), {start}
    while frontier:
        pose, steps = frontier.popleft()
        if pose in goals:
            return steps
        dx, dz = DIRECTIONS[pose.rotation]
        moves = [AgentPose(pose.x, pose.z, (pose.rotation + turn) % 360, pose.horizon) for turn in (90, 270)]
        moves += [AgentPose(pose.x, pose.z, pose.rotation, h) for h in (pose.horizon - 30, pose.horizon + 30) if h in HORIZONS]
        if (pose.cell[0] + dx, pose.cell[1] + dz) in layout.cells:
            moves.append(AgentPose(pose.x + dx * GRID_SIZE, pose.z + dz * GRID_SIZE, pose.rotation, pose.horizon))
        for move in moves:
            if move not in seen:
                seen.add(move)
                frontier.append((move, steps + 1))
    return -1


def test_eqa_start_is_ten_actions_from_the_subject():
    house = generate_house(3)
    subject = house.objects[0].object_id
    start = start_pose_near(house, subject, seed=0)
    assert start == start_pose_near(house, subject, seed=0) and start.horizon == 0
    assert path_length(house, start, subject) == EQA_START_ACTIONS
    goals = set(viewing_poses(house, subject))
    assert goals and all(path_length(house, pose, subject) == 0 for pose in list(goals)[:5])
    assert _forward_distance(house, start, goals) == EQA_START_ACTIONS
    with pytest.raises(ValueError, match="reachable"):
        path_length(house, AgentPose(-5.0, -5.0, 0, 0), subject)


def _digest(value) -> str:
    return hashlib.sha256(repr(value).encode()).hexdigest()[:16]


@pytest.mark.parametrize("name", sorted(BEFORE_FRAMES))
def test_frames_receptacles_and_things_on_furniture_leave_the_floor_as_it_was(name):
    house = load_house(name)
    cells = np.round(house.floor / GRID_SIZE).astype(int).tolist()
    floor_objects = tuple(dataclasses.astuple(obj)[:7] for obj in house.objects if obj.support is None)
    assert tuple(map(_digest, (floor_objects, cells, house.doorways, house.rooms))) == BEFORE_FRAMES[name]


def test_door_frames_stand_off_the_reachable_floor_and_the_objects(houses):
    half, edge = GRID_SIZE / 2, DOOR_WIDTH / 2
    for house in houses:
        cells = np.array(sorted(house.cells)) * GRID_SIZE
        footprints = [(o.box_min[0], o.box_min[2], o.box_max[0], o.box_max[2]) for o in house.objects]
        for door in house.doorways:
            # the THOR axes of the frame's depth and of its width
            across, along = (0, 2) if door.heading in (90, 270) else (2, 0)
            line, centre = door.center if across == 0 else door.center[::-1]
            parts = door_frame_parts(door)
            assert len(parts) == 3  # two jambs, a lintel
            for lo, hi in parts:
                # no reachable cell's square, up to the agent's camera, reaches into the frame (the
                # lintel passes overhead), nor does any object
                into = ((cells[:, 0] - half < hi[0]) & (lo[0] < cells[:, 0] + half)
                        & (cells[:, 1] - half < hi[2]) & (lo[2] < cells[:, 1] + half))
                assert lo[1] > CAMERA_HEIGHT or not into.any(), (house.scene, door)
                assert not any(_overlap((lo[0], lo[2], hi[0], hi[2]), f) for f in footprints), house.scene
                # out of the wall into both rooms
                assert lo[across] < line - WALL_THICKNESS / 2 and hi[across] > line + WALL_THICKNESS / 2
            # the jambs stand on the opening's edges, FLOOR_CLEARANCE or more from its cells
            jambs = sorted((lo[along] - centre, hi[along] - centre) for lo, hi in parts if lo[1] == 0.0)
            width = DOOR_FRAME_WIDTH / 2
            assert np.allclose(jambs, [(-edge - width, -edge + width), (edge - width, edge + width)])
            widest = max(abs(cell[along // 2] * GRID_SIZE - centre) for cell in door.cells)
            assert jambs[1][0] - widest >= FLOOR_CLEARANCE - 1e-9


def _overlap(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def test_receptacles_are_the_objects_then_the_door_frames(houses):
    for house in houses:
        specs = house.receptacles
        doorways = [f"doorway|{k}" for k in range(1, len(house.doorways) + 1)]
        assert [spec.object_id for spec in specs] == [obj.object_id for obj in house.objects] + doorways
        for spec in specs:
            assert not spec.openable and spec.capacity == 0 and spec.slots == () and not spec.placed
            assert spec.opening_pose.cell in house.cells, (house.scene, spec.object_id)
        for spec, obj in zip(specs, house.objects):
            assert (spec.object_type, spec.iquad_type) == (obj.object_type, obj.object_type)
            assert spec.facing == obj.facing
            assert spec.box_min == pytest.approx(obj.box_min) and spec.box_max == pytest.approx(obj.box_max)
            # seen from its pose by the view rule, level where any pose sees it level
            pose = spec.opening_pose
            room = house.room(obj.room)
            assert room.contains(pose.x, pose.z)
            in_room = house.floor[room.contains(house.floor[:, 0], house.floor[:, 1])]
            rotation, horizon = pose.rotation // 90, HORIZONS.index(pose.horizon)
            assert house_layout._sees(np.array([[pose.x, pose.z]]), obj)[0, rotation, horizon], spec.object_id
            assert abs(pose.horizon) == min(abs(HORIZONS[h]) for h in np.nonzero(house_layout._sees(in_room, obj))[2])
        for spec, door in zip(specs[len(house.objects):], house.doorways):
            assert (spec.object_type, spec.iquad_type, spec.facing) == ("doorway", "doorway", door.heading)
            parts = np.array(door_frame_parts(door))
            assert spec.box_min == pytest.approx(parts[:, 0].min(axis=0))
            assert spec.box_max == pytest.approx(parts[:, 1].max(axis=0))
            x, z = door.cells[1]  # the middle one, looking into rooms[1]
            assert spec.opening_pose == AgentPose(x * GRID_SIZE, z * GRID_SIZE, door.heading, 0)


def test_an_objects_opening_pose_is_one_of_its_viewing_poses():
    house = generate_house(3)
    for spec in house.receptacles[:3]:
        assert spec.opening_pose in viewing_poses(house, spec.object_id)
        assert path_length(house, spec.opening_pose, spec.object_id) == 0


def test_every_class_the_vocabulary_names_is_sized_and_coloured():
    """The houses' tables and the shared EQA vocabulary (hiprl.ontology) list the same classes."""
    from hiprl.ontology import EQA_OBJECT_CLASSES
    from hiprl.sim.house_layout import CLASS_COLOURS, OBJECT_SIZES

    assert tuple(OBJECT_SIZES) == EQA_OBJECT_CLASSES == OBJECT_CLASSES
    assert set(CLASS_COLOURS) == set(EQA_OBJECT_CLASSES)
