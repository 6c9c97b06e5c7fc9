"""Room regions: the free-space map split at the known doorways gives one region per room."""

import numpy as np
import pytest

from hiprl.controllers.agents import give_receptacles
from hiprl.controllers.answerer import room_of, room_regions
from hiprl.knowledge import FREE, OCCUPIED, Box3D, GridFrame, KnowledgeState
from hiprl.ontology import DOORWAY
from hiprl.sim.house_layout import generate_house
from hiprl.sim.types import AgentPose


def fully_known(layout, doorways: bool = True, seen: bool = True):
    """Knowledge of a house once everything is seen: the true grid, every landmark with its pose."""
    knowledge = KnowledgeState(GridFrame.around(layout.floor))
    frame = knowledge.view.space.frame
    space = knowledge.claim_space()
    space.set_cells(frame.grid_of_cells(layout.floor))
    if seen:
        space.mark_seen(np.ones(frame.shape, dtype=bool))
    give_receptacles(knowledge.claim_detections(),
                     [spec for spec in layout.receptacles if doorways or spec.iquad_type != DOORWAY])
    return knowledge.view


@pytest.mark.parametrize("index", [0, 5, 11])
def test_each_room_is_one_region_holding_exactly_its_furniture(index):
    layout = generate_house(index, "unseen")
    view = fully_known(layout)
    regions = room_regions(view)
    assert regions.count == len(layout.rooms)
    room_of_region: dict[int, str] = {}
    for known in view.receptacles():
        if known.receptacle_class == DOORWAY:
            continue
        region = regions.region_of(known)
        assert region > 0
        assert room_of_region.setdefault(region, layout.object(known.record.instance_id).room) == \
            layout.object(known.record.instance_id).room
    assert len(room_of_region) == len({obj.room for obj in layout.objects})


def test_without_doorways_the_rooms_run_together():
    layout = generate_house(0, "unseen")
    assert room_regions(fully_known(layout, doorways=False)).count == 1


def test_only_observed_floor_makes_regions():
    """A map given whole (navigation=gt) but not yet seen joins no rooms: its cells are in no region
    until seen or stood on, so a doorway not yet recognised cannot run two rooms together."""
    layout = generate_house(0, "unseen")
    assert room_regions(fully_known(layout, doorways=False, seen=False)).count == 0


def test_a_record_with_no_pose_or_an_unmapped_one_has_no_region():
    knowledge = KnowledgeState(GridFrame.around(np.array([[0.0, 0.0], [2.0, 2.0]])))
    detections = knowledge.claim_detections()
    box = Box3D((0.5, 0.0, 0.5), (1.0, 0.5, 1.0))
    detections.add_receptacle("sofa", box, 1.0, None, False, None)
    detections.add_receptacle("sofa", box, 1.0, None, False, AgentPose(x=1.5, z=1.5, rotation=0, horizon=0))
    regions = room_regions(knowledge.view)  # the map knows nothing yet
    assert [regions.region_of(k) for k in knowledge.view.receptacles()] == [0, 0]


def two_rooms_and_a_wall():
    """A wall along x = 2 m with a doorway at z = 2 m: a television in the west room, a bed just
    across the wall from it, a sofa and a fireplace far along the west room."""
    knowledge = KnowledgeState(GridFrame.around(np.array([[0.0, 0.0], [4.0, 8.0]]), margin=1))
    frame = knowledge.view.space.frame
    xs, zs = frame.cell_centres()
    cells = np.where((xs >= 0) & (xs <= 4.0) & (zs >= 0) & (zs <= 8.0), FREE, OCCUPIED).astype(np.int8)
    cells[np.isclose(xs, 2.0) & ~np.isclose(zs, 2.0)] = OCCUPIED
    space = knowledge.claim_space()
    space.set_cells(cells)
    space.mark_seen(np.ones(frame.shape, dtype=bool))
    detections = knowledge.claim_detections()

    def add(cls, x, z, pose_x):
        box = Box3D((x - 0.25, 0.0, z - 0.25), (x + 0.25, 0.8, z + 0.25))
        return detections.add_receptacle(cls, box, 1.0, None, False,
                                         AgentPose(x=pose_x, z=z, rotation=0, horizon=0))

    add(DOORWAY, 2.0, 2.0, 2.0)
    add("television", 1.5, 0.75, 1.0)
    add("bed", 2.5, 0.75, 3.0)
    add("wardrobe_cabinet", 3.25, 1.0, 3.75)
    add("sofa", 1.0, 6.0, 0.5)
    add("fireplace", 0.5, 7.25, 1.0)
    return knowledge.view


def test_the_room_is_read_from_the_region_not_from_what_is_near_across_a_wall():
    view = two_rooms_and_a_wall()
    furniture = [k for k in view.receptacles() if k.receptacle_class != DOORWAY]
    television = next(k for k in furniture if k.receptacle_class == "television")
    assert room_of(television, furniture, room_regions(view)) == "living room"
    # On a map that knows nothing (no regions), the bed across the wall, within reach, decides.
    unmapped = room_regions(KnowledgeState(view.space.frame).view)
    assert room_of(television, furniture, unmapped) == "bedroom"


def test_a_record_seen_through_a_doorway_stands_in_the_room_beyond_it():
    """A learned detection has no interaction pose; the line of sight from where the agent stood
    when it was recorded places it. A television seen from the east room through the doorway
    at (2, 2) stands in the west room, with the furniture of its own side, not the viewer's."""
    view = two_rooms_and_a_wall()
    regions = room_regions(view)
    known = {k.receptacle_class: k for k in view.receptacles()}
    west, east = regions.region_of(known["television"]), regions.region_of(known["bed"])
    assert west != east and 0 not in (west, east)
    seen = Box3D((1.25, 0.0, 0.5), (1.75, 0.8, 1.0))

    def region_seen_from(x, z):
        knowledge = KnowledgeState(view.space.frame)
        knowledge.claim_detections().add_receptacle(
            "television", seen, 1.0, None, False, None, seen_from=AgentPose(x=x, z=z, rotation=270, horizon=0))
        return regions.region_of(knowledge.view.receptacles()[0])

    assert region_seen_from(2.5, 3.25) == west  # from the east room, through the doorway
    assert region_seen_from(0.5, 2.5) == west  # from its own room
    assert region_seen_from(1.5, 0.75) == 0  # from inside its own box: no floor on the way
