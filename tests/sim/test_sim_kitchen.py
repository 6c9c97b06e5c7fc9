"""The MuJoCo kitchen: rooms build, AI2-THOR's rules, visibility, bad input (same seed, same episode:
test_simulator_contract.py)."""

from __future__ import annotations

import numpy as np
import pytest

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.ontology import can_contain
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.sim.layout import SCENES
from hiprl.sim.types import Action, AgentPose


@pytest.fixture(scope="module")
def sim():
    with KitchenSimulator("FloorPlan1") as simulator:
        simulator.reset(0)
        yield simulator


def _open(sim, receptacle_id):
    spec = sim.layout.receptacle(receptacle_id)
    assert sim.teleport(spec.opening_pose)
    return sim.step(Action("OpenObject", receptacle_id), ())


def test_every_room_builds_and_renders():
    for scene in SCENES:
        with KitchenSimulator(scene, 16, 16, ("rgb", "depth", "segmentation")) as room:
            observation = room.reset(0)
            assert observation.rgb.shape == (16, 16, 3) and observation.depth.shape == (16, 16)
            assert observation.segmentation.max() < len(observation.instance_ids)
            assert room.metadata().scene == scene


@pytest.mark.parametrize("scene", ["FloorPlan1", "FloorPlan12", "FloorPlan28"])
def test_every_opening_pose_sees_its_receptacle(scene):
    with KitchenSimulator(scene) as room:
        room.reset(0)
        unseen = []
        for spec in room.layout.receptacles:
            room.teleport(spec.opening_pose)
            if spec.openable:
                assert room.step(Action("OpenObject", spec.object_id), ()).success, spec.object_id
            if not room.metadata().object(spec.object_id).visible:
                unseen.append(spec.object_id)
            if spec.openable:
                room.step(Action("CloseObject", spec.object_id), ())
        assert not unseen


def test_plain_steps_render_nothing_and_count(sim):
    sim.reset(0)
    result = sim.step(Action("RotateRight"), ())
    assert result.success and result.observation.depth is None and result.observation.segmentation is None
    assert result.info["steps"] == 1
    result = sim.step(Action("RotateLeft"))
    assert result.observation.depth is not None and result.observation.rgb is None
    assert result.info["steps"] == 2


def test_move_ahead_only_onto_reachable_cells(sim):
    start = AgentPose(1.75, 1.75, 90, 0)  # the east edge of FloorPlan1's floor
    assert sim.teleport(start)
    result = sim.step(Action("MoveAhead"), ())
    assert not result.success and result.error == "blocked" and sim.pose == start
    sim.teleport(AgentPose(1.75, 1.75, 270, 0))
    assert sim.step(Action("MoveAhead"), ()).success and sim.pose.x == pytest.approx(1.5)
    assert not sim.teleport(AgentPose(0.0, 0.0, 0, 0))  # furniture (the island)


def test_horizon_limits(sim):
    sim.teleport(AgentPose(1.75, 1.75, 0, 60))
    assert sim.step(Action("LookDown"), ()).error == "horizon limit"
    for horizon in (30, 0, -30):
        assert sim.step(Action("LookUp"), ()).success and sim.pose.horizon == horizon
    assert sim.step(Action("LookUp"), ()).error == "horizon limit"


def test_closed_cabinet_hides_its_contents_until_opened(sim):
    sim.reset(0)
    hidden = next(o for o in sim.metadata().objects
                  if not o.is_receptacle and sim.layout.receptacle(o.parent).object_type == "Cabinet")
    cabinet = sim.layout.receptacle(hidden.parent)
    sim.teleport(cabinet.opening_pose)

    def seen():
        observation = sim.observe(("segmentation",))
        in_image = observation.instance_ids.index(hidden.object_id) in observation.segmentation
        return in_image, sim.metadata().object(hidden.object_id).visible

    assert seen() == (False, False)
    assert sim.step(Action("OpenObject", cabinet.object_id), ()).success
    assert seen() == (True, True)
    assert sim.metadata().object(cabinet.object_id).is_open
    assert sim.step(Action("CloseObject", cabinet.object_id), ()).success
    assert seen() == (False, False)


def test_drawer_contents_ride_along(sim):
    for seed in range(20):
        sim.reset(seed)
        in_drawer = [o for o in sim.metadata().objects
                     if not o.is_receptacle and o.parent.startswith("Drawer")]
        if in_drawer:
            break
    obj = in_drawer[0]
    before = np.array(obj.position)
    assert _open(sim, obj.parent).success
    after = np.array(sim.metadata().object(obj.object_id).position)
    assert np.linalg.norm(after - before) > 0.2


def _find_object(sim, openable: bool):
    for seed in range(30):
        sim.reset(seed)
        for obj in sim.metadata().objects:
            if not obj.is_receptacle and sim.layout.receptacle(obj.parent).openable == openable:
                return obj
    raise AssertionError("no such object in 30 episodes")


def test_pickup_and_put_rules(sim):
    obj = _find_object(sim, openable=False)
    spec = sim.layout.receptacle(obj.parent)
    far = max(sim.layout.floor, key=lambda c: np.hypot(c[0] - spec.center[0], c[1] - spec.center[2]))
    sim.teleport(AgentPose(float(far[0]), float(far[1]), 0, 0))
    assert sim.step(Action("PickupObject", obj.object_id), ()).error in ("not visible", "out of reach")
    sim.teleport(spec.opening_pose)
    assert sim.metadata().object(obj.object_id).visible
    assert sim.step(Action("PickupObject", spec.object_id), ()).error == "not pickupable"
    result = sim.step(Action("PickupObject", obj.object_id), ())
    assert result.success and result.observation.held_object == obj.object_id
    assert sim.metadata().held_object == obj.object_id
    held = sim.metadata().object(obj.object_id)
    assert held.parent is None and not held.visible  # carried, not drawn
    other = next((o for o in sim.metadata().objects if not o.is_receptacle and o.visible), None)
    if other is not None:
        assert sim.step(Action("PickupObject", other.object_id), ()).error == "hands full"
    assert sim.step(Action("PutObject", obj.object_id), ()).error == "not a receptacle"
    result = sim.step(Action("PutObject", spec.object_id), ())
    assert result.success and sim.held_object is None
    state = sim.metadata().object(obj.object_id)
    assert state.parent == spec.object_id and state.visible
    assert sim.step(Action("PutObject", spec.object_id), ()).error == "nothing held"


def test_put_into_closed_and_full_receptacles(sim):
    for seed in range(60):
        sim.reset(seed)
        objects = [o for o in sim.metadata().objects if not o.is_receptacle]
        full = [r for r in sim.layout.receptacles
                if r.capacity and len(sim.metadata().object(r.object_id).contents) == r.capacity]
        pairs = [(o, r) for r in full for o in objects
                 if o.parent != r.object_id and not sim.layout.receptacle(o.parent).openable
                 and can_contain(r.object_type, o.object_type)]
        if pairs:
            break
    obj, target = pairs[0]
    sim.teleport(sim.layout.receptacle(obj.parent).opening_pose)
    assert sim.step(Action("PickupObject", obj.object_id), ()).success
    fridge = next(r for r in sim.layout.receptacles if r.object_type == "Fridge")
    sim.teleport(fridge.opening_pose)
    assert sim.step(Action("PutObject", fridge.object_id), ()).error == "closed"
    sim.teleport(target.opening_pose)
    if target.openable:
        assert sim.step(Action("OpenObject", target.object_id), ()).success
    assert sim.step(Action("PutObject", target.object_id), ()).error == "receptacle full"
    assert sim.held_object == obj.object_id


def test_depth_is_z_depth_in_metres(sim):
    sim.reset(0)
    sim.teleport(AgentPose(1.75, 1.75, 90, 0))  # facing the east wall
    depth = sim.observe(("depth",)).depth
    wall = sim.layout.bounds[2]
    assert depth[depth.shape[0] // 2].std() < 0.05  # a flat wall is flat in z-depth
    assert depth[depth.shape[0] // 2].mean() == pytest.approx(wall - 1.75, abs=0.1)
    fx, fy, cx, _cy = sim.intrinsics
    assert fx == fy and cx == sim.width / 2


def test_bad_input(sim):
    with pytest.raises(ValueError, match="FloorPlan0"):
        KitchenSimulator("FloorPlan0")
    with pytest.raises(ValueError, match="modality"):
        KitchenSimulator("FloorPlan1", modalities=("thermal",))
    result = sim.step(Action("Jump"), ())
    assert not result.success and result.error.startswith("unknown action 'Jump'")
    assert sim.step(Action("OpenObject", "Cabinet|nowhere"), ()).error == "unknown object"
    assert sim.step(Action("OpenObject"), ()).error == "no object id"
    counter = next(r for r in sim.layout.receptacles if r.object_type == "CounterTop")
    assert sim.step(Action("OpenObject", counter.object_id), ()).error == "not openable"
    with pytest.raises(ValueError, match="Action"):
        sim.step("MoveAhead")
    with pytest.raises(ValueError, match="reachable"):
        sim.reset(0, AgentPose(100.0, 100.0, 0, 0))
    assert not sim.teleport(AgentPose(1.75, 1.75, 45, 0))
