import pytest
from task_scenes import kitchen, obj

from hiprl.tasks import ParsedQuestion, VSPEpisode, iqa_answer, vsp_success

MUGS = (obj("Mug|1", "Mug", "Fridge|1"), obj("Mug|2", "Mug", "Drawer|1"), obj("Mug|3", "Mug", "CounterTop|1"))


@pytest.mark.parametrize(
    ("question", "truth"),
    [
        ("Is there a mug in the room?", True),
        ("Do we have any apples?", False),
        ("How many mugs are there in the room?", 3),
        ("Count the number of forks in this room.", 0),
        ("Is there a mug in the fridge?", True),
        ("Can you find a mug in a cabinet?", True),  # the drawer counts as a cabinet
        ("Is there a mug in the microwave?", False),
    ],
)
def test_answers_count_every_object_by_its_receptacle_class(question, truth):
    answer = iqa_answer(question, kitchen(*MUGS))
    assert answer == truth and type(answer) is type(truth)


def test_a_held_object_is_in_the_room_but_in_no_receptacle():
    metadata = kitchen(obj("Egg|1", "Egg", None), held="Egg|1")
    assert iqa_answer(ParsedQuestion("existence", "Egg", None), metadata) is True
    assert iqa_answer(ParsedQuestion("counting", "Egg", None), metadata) == 1
    assert iqa_answer(ParsedQuestion("contains", "Egg", "Fridge"), metadata) is False


def test_a_held_object_left_out_of_the_objects_still_counts():
    metadata = kitchen(obj("Egg|1", "Egg", "Fridge|1"), held="Egg|2")
    assert iqa_answer(ParsedQuestion("counting", "Egg", None), metadata) == 2
    assert iqa_answer(ParsedQuestion("counting", "Egg", "Fridge"), metadata) == 1


PUT_MUG_IN_SINK = VSPEpisode("FloorPlan1", 0, "Put a mug in the sink.", "Mug", "Sink")


def test_vsp_succeeds_with_the_object_in_the_target_and_everything_closed():
    assert vsp_success(PUT_MUG_IN_SINK, kitchen(obj("Mug|1", "Mug", "Sink|1")))


@pytest.mark.parametrize(
    "metadata",
    [
        kitchen(obj("Mug|1", "Mug", "CounterTop|1")),  # not in the target
        kitchen(obj("Mug|1", "Mug", "Sink|1"), fridge_open=True),  # something left open
        kitchen(obj("Mug|1", "Mug", None), held="Mug|1"),  # still in hand
        kitchen(held="Mug|1"),  # in hand, left out of the objects
        kitchen(obj("Bowl|1", "Bowl", "Sink|1")),  # another class
    ],
)
def test_vsp_fails_otherwise(metadata):
    assert not vsp_success(PUT_MUG_IN_SINK, metadata)
