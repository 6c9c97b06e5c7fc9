import dataclasses

import numpy as np
import pytest

from hiprl.knowledge import (
    FREE,
    OBJECT_MAP_CLASSES,
    OCCUPIED,
    Box3D,
    Goal,
    GridFrame,
    KnowledgeState,
    SectionClaimed,
    object_map,
)
from hiprl.sim.types import AgentPose

FLOOR = np.array([[x * 0.25, z * 0.25] for x in range(-2, 3) for z in range(6)])


@pytest.fixture
def knowledge():
    return KnowledgeState(GridFrame.around(FLOOR, margin=2))


def test_each_writer_can_be_claimed_once(knowledge):
    knowledge.claim_space()
    knowledge.claim_detections()
    knowledge.claim_interaction()
    knowledge.claim_goal()
    for claim in (knowledge.claim_space, knowledge.claim_detections, knowledge.claim_interaction,
                  knowledge.claim_goal):
        with pytest.raises(SectionClaimed, match="already held"):
            claim()


def test_the_view_offers_no_way_to_write(knowledge):
    view = knowledge.view
    public = {name for name in dir(view) if not name.startswith("_")}
    assert not any(name.startswith(("set", "add", "mark", "update", "put", "pick", "claim")) for name in public)
    with pytest.raises(ValueError, match="read-only"):
        view.space.cells[0, 0] = OCCUPIED
    with pytest.raises(ValueError, match="read-only"):
        view.space.seen[0, 0] = True


def test_forcing_a_read_only_map_writable_changes_nothing(knowledge):
    cells = knowledge.view.space.cells
    cells.setflags(write=True)
    cells[...] = OCCUPIED
    assert not (knowledge.view.space.cells == OCCUPIED).any()


def test_records_handed_out_are_immutable(knowledge):
    detections, interaction = knowledge.claim_detections(), knowledge.claim_interaction()
    rec = detections.add_receptacle("Cabinet", Box3D((0, 0, 0), (1, 1, 1)), 1.0, "Cabinet|1", True, None)
    detections.add_object("Mug", Box3D((0.2, 0.2, 0.2), (0.3, 0.3, 0.3)), 1.0, "Mug|1", rec)
    known = knowledge.view.receptacles()[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        known.status.opened = True
    with pytest.raises(dataclasses.FrozenInstanceError):
        knowledge.view.objects()[0].record.container = None
    interaction.set_status(rec, opened=True)
    assert not known.status.opened and knowledge.view.receptacle(rec).status.opened


def test_writers_only_reach_their_own_section(knowledge):
    space, detections = knowledge.claim_space(), knowledge.claim_detections()
    public = lambda obj: {n for n in dir(obj) if not n.startswith("_")}
    assert public(space) == {"set_cells", "mark", "mark_seen", "record_visit"}
    assert public(detections) == {"add_object", "update_object", "add_receptacle", "update_receptacle"}
    space.mark(np.array([0]), np.array([0]), FREE)
    assert knowledge.view.space.cells[0, 0] == FREE
    assert knowledge.view.objects() == () and knowledge.view.receptacles() == ()


def test_holding_and_putting_move_an_object(knowledge):
    detections, interaction = knowledge.claim_detections(), knowledge.claim_interaction()
    table = detections.add_receptacle("TableTop", Box3D((0, 0, 0), (1, 1, 1)), 1.0, None, False, None)
    sink = detections.add_receptacle("Sink", Box3D((2, 0, 0), (3, 1, 1)), 1.0, None, False, None)
    mug = detections.add_object("Mug", Box3D((0.2, 1, 0.2), (0.3, 1.1, 0.3)), 1.0, None, table)
    interaction.pick_up(mug)
    assert knowledge.view.held.record_id == mug and knowledge.view.object(mug).container is None
    interaction.put(sink)
    assert knowledge.view.held is None and knowledge.view.object(mug).container == sink
    with pytest.raises(ValueError, match="nothing held"):
        interaction.put(sink)
    with pytest.raises(KeyError):
        interaction.set_status("rec99", checked=True)


def test_goal_is_set_by_its_writer(knowledge):
    assert knowledge.view.goal is None
    knowledge.claim_goal().set(Goal("iqa_contains", "Mug", "Fridge"))
    assert knowledge.view.goal == Goal("iqa_contains", "Mug", "Fridge")


def test_grid_frame_covers_the_floor_with_a_margin():
    frame = GridFrame.around(FLOOR, margin=2)
    assert frame.shape == (5 + 4, 6 + 4)
    grid = frame.grid_of_cells(FLOOR)
    assert (grid == FREE).sum() == len(FLOOR)
    assert frame.contains(AgentPose(0.5, 1.25, 0, 0).cell) and not frame.contains((10, 10))
    with pytest.raises(ValueError, match="non-empty"):
        GridFrame.around(np.zeros((0, 2)))


def test_object_map_counts_objects_and_covers_receptacles(knowledge):
    detections = knowledge.claim_detections()
    table = detections.add_receptacle("TableTop", Box3D((0.0, 0, 0.5), (0.5, 0.9, 1.0)), 1.0, None, False, None)
    for i in range(2):
        detections.add_object("Mug", Box3D((0.2 + i * 0.01, 0.9, 0.7), (0.3, 1.0, 0.8)), 1.0, None, table)
    grid = object_map(knowledge.view)
    frame = knowledge.view.space.frame
    assert grid.shape == (len(OBJECT_MAP_CLASSES),) + frame.shape
    assert grid[OBJECT_MAP_CLASSES.index("Mug")].sum() == 2
    assert grid[OBJECT_MAP_CLASSES.index("TableTop")].sum() == 9  # cells x 0..2, z 2..4
