import numpy as np
import pytest

from hiprl.controllers import answer
from hiprl.controllers.answerer import most_likely_room
from hiprl.knowledge import Box3D, Goal, GridFrame, KnowledgeState

BOX = Box3D((0.0, 0.0, 0.0), (0.1, 0.1, 0.1))


def knowledge_with(mugs_in: list[str]):
    knowledge = KnowledgeState(GridFrame.around(np.array([[0.0, 0.0], [1.0, 1.0]])))
    detections = knowledge.claim_detections()
    ids = {cls: detections.add_receptacle(cls, BOX, 1.0, None, cls != "TableTop", None)
           for cls in ("Fridge", "Cabinet", "TableTop")}
    for cls in mugs_in:
        detections.add_object("Mug", BOX, 1.0, None, ids[cls])
    detections.add_object("Apple", BOX, 1.0, None, ids["Fridge"])
    return knowledge.view


def test_existence():
    assert answer(knowledge_with(["Cabinet"]), Goal("iqa_existence", "Mug")) is True
    assert answer(knowledge_with([]), Goal("iqa_existence", "Mug")) is False


def test_counting_is_capped_at_iquads_largest_answer():
    assert answer(knowledge_with(["Cabinet", "TableTop"]), Goal("iqa_counting", "Mug")) == 2
    assert answer(knowledge_with(["Cabinet"] * 5), Goal("iqa_counting", "Mug")) == 3
    assert answer(knowledge_with([]), Goal("iqa_counting", "Mug")) == 0


def test_contains_looks_at_the_container_class():
    view = knowledge_with(["Cabinet"])
    assert answer(view, Goal("iqa_contains", "Mug", "Cabinet")) is True
    assert answer(view, Goal("iqa_contains", "Mug", "Fridge")) is False
    assert answer(view, Goal("iqa_contains", "Apple", "Fridge")) is True


def test_vsp_has_no_answer():
    assert answer(knowledge_with(["Cabinet"]), Goal("vsp", "Mug", "Sink")) is None


def house_knowledge(*furniture: tuple[str, tuple[float, float]]):
    """Knowledge of a house: each piece of furniture a 0.5 m box at (x, z) on the floor."""
    knowledge = KnowledgeState(GridFrame.around(np.array([[0.0, 0.0], [8.0, 8.0]])))
    detections = knowledge.claim_detections()
    for cls, (x, z) in furniture:
        detections.add_receptacle(cls, Box3D((x, 0.0, z), (x + 0.5, 0.8, z + 0.5)), 1.0, None, False, None)
    return knowledge.view


def test_eqa_relate_names_the_nearest_furniture_not_a_doorway():
    view = house_knowledge(("sofa", (2.0, 2.0)), ("doorway", (2.6, 2.0)), ("table", (2.8, 2.0)),
                           ("plant", (5.0, 5.0)))
    assert answer(view, Goal("eqa", "sofa", asks="relate", relation="next to")) == "table"


def test_eqa_location_is_the_room_type_its_neighbours_point_to():
    bedroom = house_knowledge(("television", (2.0, 2.0)), ("bed", (3.0, 2.0)), ("wardrobe_cabinet", (2.0, 3.5)))
    living_room = house_knowledge(("television", (2.0, 2.0)), ("sofa", (3.0, 2.0)), ("fireplace", (2.0, 3.5)))
    assert answer(bedroom, Goal("eqa", "television", asks="location")) == "bedroom"
    assert answer(living_room, Goal("eqa", "television", asks="location")) == "living room"


def test_eqa_without_the_subject_gives_no_answer():
    view = house_knowledge(("table", (2.0, 2.0)))
    assert answer(view, Goal("eqa", "sofa", asks="color")) is None
    assert answer(view, Goal("eqa", "sofa", asks="location")) is None


def test_eqa_names_the_subject_in_the_room_the_question_names():
    """Two sofas: "the sofa in the bedroom" is the one among bedroom furniture."""
    view = house_knowledge(("sofa", (1.0, 1.0)), ("television", (1.8, 1.0)), ("fireplace", (1.0, 2.0)),
                           ("sofa", (7.0, 7.0)), ("bed", (6.0, 7.0)), ("wardrobe_cabinet", (7.0, 6.0)))
    assert answer(view, Goal("eqa", "sofa", asks="relate", room="bedroom", relation="next to")) == "bed"
    assert answer(view, Goal("eqa", "sofa", asks="relate", room="living room", relation="next to")) == "television"


def stacked_knowledge(*boxes: tuple[str, tuple[float, float, float], tuple[float, float, float]]):
    """Knowledge of furniture with the given boxes (class, min, max), as rough as boxes from depth."""
    knowledge = KnowledgeState(GridFrame.around(np.array([[0.0, 0.0], [8.0, 8.0]])))
    detections = knowledge.claim_detections()
    for cls, lo, hi in boxes:
        detections.add_receptacle(cls, Box3D(lo, hi), 1.0, None, False, None)
    return knowledge.view


def relate(view, subject: str, relation: str):
    return answer(view, Goal("eqa", subject, asks="relate", relation=relation))


def test_eqa_relate_tells_on_and_below_from_above_and_under():
    """A plant on a tv stand, a television hung on the wall over a sofa, a table beside the sofa and
    an ottoman on the sofa's other side, seen only from above (its box starts 0.3 m up)."""
    view = stacked_knowledge(
        ("tv_stand", (1.0, 0.0, 1.0), (2.4, 0.5, 1.45)), ("plant", (1.4, 0.56, 1.05), (1.7, 1.0, 1.35)),
        ("sofa", (4.0, 0.02, 1.0), (6.0, 0.85, 1.9)), ("television", (4.5, 1.25, 1.0), (5.5, 1.85, 1.12)),
        ("table", (6.1, 0.0, 1.0), (6.9, 0.75, 1.8)), ("ottoman", (3.35, 0.3, 1.2), (3.95, 0.45, 1.8)))
    assert relate(view, "tv_stand", "on") == "plant" and relate(view, "tv_stand", "above") is None
    assert relate(view, "plant", "below") == "tv_stand" and relate(view, "plant", "under") is None
    assert relate(view, "sofa", "above") == "television" and relate(view, "sofa", "on") is None
    assert relate(view, "television", "under") == "sofa" and relate(view, "television", "below") is None
    # next to: never a thing on or over furniture (the plant is nearest the tv stand, the
    # television the sofa), but furniture seen only from above is still furniture
    assert relate(view, "sofa", "next to") == "ottoman"
    assert relate(view, "tv_stand", "next to") == "ottoman"
    assert relate(view, "table", "next to") == "sofa"


def test_eqa_relate_refuses_a_relation_it_does_not_know():
    view = stacked_knowledge(("sofa", (4.0, 0.0, 1.0), (6.0, 0.85, 1.9)))
    with pytest.raises(ValueError, match="unknown EQA relation 'behind'"):
        relate(view, "sofa", "behind")


def test_room_statistics_count_what_stands_on_furniture():
    """A television among a dishwasher and chairs can stand on the kitchen's table; counted as floor
    furniture alone, televisions would all be the living room's."""
    assert most_likely_room("television", ["dishwasher", "chair"]) == "kitchen"
    assert most_likely_room("television", ["sofa", "fireplace"]) == "living room"
