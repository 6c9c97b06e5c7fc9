"""The MuJoCo house simulator: builds and renders, AI2-THOR's rules, masks and metadata, door
frames and opening poses (same seed, same episode: test_simulator_contract.py)."""

from __future__ import annotations

import numpy as np
import pytest

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.sim.house import HouseSimulator
from hiprl.sim.house_layout import (
    DOOR_FRAME_PROUD,
    WALL_THICKNESS,
    HouseObjectState,
    generate_house,
    viewing_poses,
)
from hiprl.sim.layout import DIRECTIONS
from hiprl.sim.show import main as show
from hiprl.sim.types import GRID_SIZE, Action, AgentPose

SMALL = 64


def _house_with(rooms: int):
    return next(h for h in map(generate_house, range(40)) if len(h.rooms) == rooms)


@pytest.fixture(scope="module")
def sim():
    with HouseSimulator(_house_with(3), SMALL, SMALL, ("rgb", "depth", "segmentation")) as simulator:
        simulator.reset(0)
        yield simulator


def test_reset_observes_the_asked_modalities(sim):
    observation = sim.reset(0)
    assert observation.rgb.shape == (SMALL, SMALL, 3) and observation.depth.shape == (SMALL, SMALL)
    # the furniture, then the door frames: the layout's receptacles
    doorways = tuple(f"doorway|{k}" for k in range(1, len(sim.layout.doorways) + 1))
    assert observation.instance_ids == ("",) + tuple(obj.object_id for obj in sim.layout.objects) + doorways
    assert observation.instance_ids[1:] == tuple(spec.object_id for spec in sim.layout.receptacles)
    assert observation.pose.cell in sim.layout.cells
    assert sim.reset(0, modalities=()).depth is None


def test_metadata_carries_class_colour_and_room(sim):
    sim.reset(0)
    metadata = sim.metadata()
    assert metadata.scene == sim.layout.scene and metadata.held_object is None
    assert [state.object_id for state in metadata.objects] == [obj.object_id for obj in sim.layout.objects]
    for state, obj in zip(metadata.objects, sim.layout.objects):
        assert isinstance(state, HouseObjectState)
        assert (state.object_type, state.colour, state.room) == (obj.object_type, obj.colour, obj.room)
        assert state.room_type == sim.layout.room(obj.room).room_type
        assert state.box_min == obj.box_min and not state.pickupable and not state.openable


def test_masks_and_metadata_agree(sim):
    for obj in sim.layout.objects:
        poses = viewing_poses(sim.layout, obj.object_id)
        assert sim.teleport(poses[len(poses) // 2])
        observation = sim.observe(("segmentation",))
        in_mask = {observation.instance_ids[i] for i in np.unique(observation.segmentation)} - {""}
        visible = {state.object_id for state in sim.metadata().objects if state.visible}
        assert obj.object_id in in_mask, obj.object_id
        assert visible <= in_mask


def test_every_object_is_seen_from_its_opening_pose(sim):
    for index, spec in enumerate(sim.layout.receptacles[:len(sim.layout.objects)], start=1):
        assert sim.teleport(spec.opening_pose)
        assert (sim.observe(("segmentation",)).segmentation == index).sum() >= 4, spec.object_id


def _before_the_doorway(door, steps: int, from_second_room: bool, horizon: int) -> AgentPose:
    """The pose `steps` cells before a doorway's middle cell, facing through it."""
    heading = (door.heading + 180) % 360 if from_second_room else door.heading
    dx, dz = DIRECTIONS[heading]
    x, z = door.cells[1]
    return AgentPose((x - steps * dx) * GRID_SIZE, (z - steps * dz) * GRID_SIZE, heading, horizon)


@pytest.mark.parametrize("seg_backend", ["gl", "raycast"])
def test_door_frames_are_seen_from_both_rooms(sim, seg_backend):
    with HouseSimulator(sim.layout, SMALL, SMALL, ("depth", "segmentation"), seg_backend) as house:
        house.reset(0, modalities=())
        for k, door in enumerate(house.layout.doorways, start=1):
            index = house.observe(()).instance_ids.index(f"doorway|{k}")
            for from_second_room in (False, True):
                # two cells before it the frame is outside the level view; looking up, the agent sees its lintel
                assert house.teleport(_before_the_doorway(door, 2, from_second_room, -30))
                assert (house.observe().segmentation == index).sum() >= 4, (k, from_second_room)
                # three cells before it, level, the jambs, which depth puts where they stand
                if house.teleport(_before_the_doorway(door, 3, from_second_room, 0)):
                    observation = house.observe()
                    frame = observation.segmentation == index
                    assert frame.sum() >= 4, (k, from_second_room)
                    half_depth = WALL_THICKNESS / 2 + DOOR_FRAME_PROUD  # about the wall line, 3 cells ahead
                    seen = observation.depth[frame]
                    assert seen.min() >= 3 * GRID_SIZE - half_depth - 1e-3
                    assert seen.max() <= 3 * GRID_SIZE + half_depth + 1e-3


def test_the_agent_walks_through_a_doorway(sim):
    door = sim.layout.doorways[0]
    dx, dz = DIRECTIONS[door.heading]
    x, z = door.cells[1]
    start = AgentPose((x - dx) * GRID_SIZE, (z - dz) * GRID_SIZE, door.heading, 0)
    assert sim.layout.room_at(start.x, start.z).room_id == door.rooms[0]
    sim.reset(0, start, ())
    for _ in range(2):
        assert sim.step(Action("MoveAhead"), ()).success
    assert sim.layout.room_at(sim.pose.x, sim.pose.z).room_id == door.rooms[1]
    assert sim.steps == 2


def test_walls_and_objects_block(sim):
    doors = {cell for door in sim.layout.doorways for cell in door.cells}
    room = sim.layout.rooms[0]
    x0, z0, x1, z1 = room.grid_bounds
    against_wall = [(cell, rotation) for cell in sim.layout.cells for rotation, (dx, dz) in DIRECTIONS.items()
                    if room.contains(cell[0] * GRID_SIZE, cell[1] * GRID_SIZE)
                    and (cell[0] + dx in (x0, x1) or cell[1] + dz in (z0, z1))
                    and (cell[0] + dx, cell[1] + dz) not in doors]
    assert against_wall
    for (x, z), rotation in against_wall[:10]:
        assert sim.teleport(AgentPose(x * GRID_SIZE, z * GRID_SIZE, rotation, 0))
        assert sim.step(Action("MoveAhead"), ()).error == "blocked"
    obj = sim.layout.objects[0]
    assert not sim.teleport(AgentPose(round(obj.center[0] / GRID_SIZE) * GRID_SIZE,
                                      round(obj.center[2] / GRID_SIZE) * GRID_SIZE, 0, 0))


def test_furniture_and_doorways_are_not_interactive(sim):
    sim.reset(0)
    for obj in (sim.layout.objects[0].object_id, "doorway|1"):
        assert sim.step(Action("OpenObject", obj), ()).error == "not openable"
        assert sim.step(Action("PickupObject", obj), ()).error == "not pickupable"
        assert sim.step(Action("PutObject", obj), ()).error == "nothing held"
    assert sim.step(Action("OpenObject", "sofa|99"), ()).error == "unknown object"


def test_bad_input():
    with pytest.raises(ValueError, match="unknown house index 700"):
        HouseSimulator("house-train-700")
    with pytest.raises(ValueError, match="modality"):
        HouseSimulator("house-train-0", modalities=("thermal",))
    with HouseSimulator("house-train-0", 16, 16) as house, pytest.raises(ValueError, match="reachable"):
        house.reset(0, AgentPose(-3.0, -3.0, 0, 0))


def test_show_draws_a_house(tmp_path):
    assert show(["house-unseen-2", "--size", "32", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "start.png").is_file() and (tmp_path / "map.png").is_file()
