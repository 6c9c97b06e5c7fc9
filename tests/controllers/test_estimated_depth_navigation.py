"""Acting on a learned network's beliefs: mapping with estimated depth (`depth_relative_error` >
0), on the stand-in kitchen (tests/controllers/fake_kitchen.py), whose error must not put walls
on the floor; and where to stand to look through a doorway that has no pose from the layout."""

from dataclasses import dataclass

import numpy as np
from fake_kitchen import FakeKitchen

from hiprl.controllers import Actor, NavigationConfig, Navigator
from hiprl.controllers.planner import doorway_pose
from hiprl.knowledge import FREE, OCCUPIED, Box3D, GridFrame, KnowledgeState
from hiprl.sim.types import AgentPose

SCENE = "FloorPlan1"


@dataclass(frozen=True)
class ShortDepth:
    """The depth camera's depth, seen `factor` times as far (a network that sees the room
    short), claiming `depth_relative_error`."""

    factor: float = 0.9
    depth_relative_error: float = 0.1
    depth_modalities: tuple[str, ...] = ("depth",)

    def depth(self, observation, intrinsics):
        return observation.depth * self.factor


def mapped_navigator(depth):
    sim = FakeKitchen(SCENE)
    actor = Actor(sim, 400)
    actor.reset(0)
    frame = GridFrame.around(sim.layout.floor, margin=4)
    knowledge = KnowledgeState(frame)
    navigator = Navigator(knowledge.view, knowledge.claim_space(), actor, NavigationConfig(mode="mapped"),
                          sim.intrinsics, depth=depth)
    return sim, actor, knowledge.view, navigator


def false_obstacles(depth) -> int:
    """Reachable cells mapped occupied after views all round the start, looking level and down."""
    sim, actor, view, navigator = mapped_navigator(depth)
    for _ in range(4):
        for look in ("LookDown", "LookUp"):
            navigator.observe(actor.observe(depth.depth_modalities))
            actor.step(look)
        actor.step("RotateRight")
    truth = view.space.frame.grid_of_cells(sim.layout.floor)
    return int(((view.space.cells == OCCUPIED) & (truth == FREE)).sum())


def test_the_depths_error_widens_the_maps_height_tests():
    # Depth 10% short lifts floor points about 0.15 m, an obstacle's height: believed exact,
    # it walls floor in; allowed for, far less of it.
    exact_belief = false_obstacles(ShortDepth(depth_relative_error=0.0))
    allowed_for = false_obstacles(ShortDepth(depth_relative_error=0.1))
    assert exact_belief > 10
    assert allowed_for <= exact_belief / 3


def doorway_in(cells: np.ndarray, centre, size):
    knowledge = KnowledgeState(GridFrame(origin=(0, 0), shape=cells.shape))
    knowledge.claim_space().set_cells(cells)
    record_id = knowledge.claim_detections().add_receptacle("doorway", Box3D.from_centre(centre, size), 1.0,
                                                            None, False, None)
    return knowledge.view, knowledge.view.receptacle(record_id)


def test_a_doorway_is_looked_through_from_its_opening_facing_away_from_the_agent():
    # A frame in a wall along x (thin in z) whose opening's middle cell is (8, 12).
    cells = np.full((20, 20), FREE, dtype=np.int8)
    view, frame = doorway_in(cells, (2.0, 1.0, 3.0), (1.1, 2.0, 0.2))
    from_south = doorway_pose(view, frame, AgentPose(x=1.0, z=1.0, rotation=90, horizon=30))
    assert (from_south.cell, from_south.rotation, from_south.horizon) == ((8, 12), 0, 0)
    assert doorway_pose(view, frame, AgentPose(x=3.0, z=4.5, rotation=0, horizon=0)).rotation == 180
    # A box that does not tell the wall's normal (seen from one side only): the way to it.
    view, square = doorway_in(cells, (2.0, 1.0, 3.0), (0.5, 2.0, 0.5))
    assert doorway_pose(view, square, AgentPose(x=0.0, z=2.75, rotation=0, horizon=0)).rotation == 90


def test_a_doorways_cell_mapped_occupied_gives_way_to_the_nearest_one_that_is_not():
    # The frame's jambs, mapped from depth, often fill the opening's cell.
    cells = np.full((20, 20), FREE, dtype=np.int8)
    cells[8, 12] = OCCUPIED
    view, frame = doorway_in(cells, (2.0, 1.0, 3.0), (1.1, 2.0, 0.2))
    pose = doorway_pose(view, frame, AgentPose(x=1.0, z=1.0, rotation=0, horizon=0))
    a, b = pose.cell
    assert abs(a - 8) + abs(b - 12) == 1
    cells[7:10, 11:14] = OCCUPIED
    view, frame = doorway_in(cells, (2.0, 1.0, 3.0), (1.1, 2.0, 0.2))
    assert doorway_pose(view, frame, AgentPose(x=1.0, z=1.0, rotation=0, horizon=0)) is None
