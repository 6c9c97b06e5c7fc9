import numpy as np

from hiprl.controllers import answer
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
