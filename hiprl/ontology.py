"""The class vocabulary every part of hiprl shares.

AI2-THOR names receptacles finely (Cabinet, Drawer, CounterTop, DiningTable,
...); IQUAD V1 asks about seven coarser receptacle classes. The simulator keeps
the AI2-THOR class of each receptacle and this module maps it onto IQUAD's, so
that questions, goals and the planner all speak IQUAD's language.

Mapping (AI2-THOR -> IQUAD) and why:
- Cabinet, Drawer, Safe -> Cabinet: closed, openable storage searched the same
  way (open, look, close).
- CounterTop, DiningTable, SideTable, Shelf -> TableTop: open horizontal
  surfaces whose contents are seen without interaction.
- Fridge, Microwave, Sink, GarbageCan, StoveBurner keep their names.

Which small objects each IQUAD receptacle class can hold follows AI2-THOR's
receptacle rules restricted to IQUAD's 13 small classes. A StoveBurner holds
only pots, pans and kettles in AI2-THOR, none of the 13, so nothing is ever
spawned on one and no goal needs to check one.

EQA's houses (hiprl.sim.house_layout) are labelled in EQA V1's furniture classes
(lower case, as EQA spells them) plus `doorway`. A `Vocabulary` bundles what the
detector names, the knowledge state records and the planner types for one kind of
scene: `IQUAD` for the kitchens, `EQA` for the houses. In EQA's every class is a
place the planner can go to and look at (a non-openable receptacle holding
nothing): the planner's domain stays the paper's.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

SMALL_OBJECT_CLASSES: tuple[str, ...] = (
    "Spoon", "Potato", "Fork", "Plate", "Egg", "Tomato", "Bowl",
    "Lettuce", "Apple", "Knife", "Container", "Bread", "Mug",
)


def is_receptacle_class(object_class: str) -> bool:
    """Whether a class is a receptacle (or, in EQA's houses, other furniture): anything that is
    not one of the small objects an agent picks up."""
    return object_class not in SMALL_OBJECT_CLASSES


IQUAD_RECEPTACLE_CLASSES: tuple[str, ...] = (
    "Sink", "StoveBurner", "TableTop", "GarbageCan", "Microwave", "Fridge", "Cabinet",
)

#: IQUAD's class list in its index order (object_id / container_id in its CSVs).
IQUAD_CLASSES: tuple[str, ...] = ("Background",) + SMALL_OBJECT_CLASSES + IQUAD_RECEPTACLE_CLASSES

#: container_id meaning "the whole room" in IQUAD's CSVs.
IQUAD_ROOM_CONTAINER_ID = 21

AI2THOR_TO_IQUAD: dict[str, str] = {
    "Cabinet": "Cabinet",
    "Drawer": "Cabinet",
    "Safe": "Cabinet",
    "CounterTop": "TableTop",
    "DiningTable": "TableTop",
    "SideTable": "TableTop",
    "Shelf": "TableTop",
    "Fridge": "Fridge",
    "Microwave": "Microwave",
    "Sink": "Sink",
    "GarbageCan": "GarbageCan",
    "StoveBurner": "StoveBurner",
}

#: IQUAD receptacle classes that open and close.
OPENABLE_CLASSES: frozenset[str] = frozenset({"Fridge", "Cabinet", "Microwave"})

_ALL = frozenset(SMALL_OBJECT_CLASSES)
CAN_CONTAIN: dict[str, frozenset[str]] = {
    "TableTop": _ALL,
    "Fridge": frozenset({"Potato", "Plate", "Egg", "Tomato", "Bowl", "Lettuce",
                         "Apple", "Container", "Bread", "Mug"}),
    "Microwave": frozenset({"Potato", "Plate", "Egg", "Tomato", "Bowl", "Apple",
                            "Container", "Bread", "Mug"}),
    "Cabinet": frozenset({"Spoon", "Fork", "Knife", "Plate", "Bowl", "Container", "Mug"}),
    "Sink": _ALL - {"Bread"},
    "GarbageCan": frozenset({"Potato", "Egg", "Tomato", "Lettuce", "Apple", "Bread"}),
    "StoveBurner": frozenset(),
}

#: The six VSP target receptacle classes: every IQUAD receptacle class that can
#: hold at least one of the small classes (all but StoveBurner).
VSP_TARGET_CLASSES: tuple[str, ...] = tuple(c for c in IQUAD_RECEPTACLE_CLASSES if CAN_CONTAIN[c])

SINGULAR: dict[str, str] = {
    "Spoon": "spoon", "Potato": "potato", "Fork": "fork", "Plate": "plate", "Egg": "egg",
    "Tomato": "tomato", "Bowl": "bowl", "Lettuce": "head of lettuce", "Apple": "apple",
    "Knife": "knife", "Container": "container", "Bread": "loaf of bread", "Mug": "mug",
    "Sink": "sink", "StoveBurner": "stove burner", "TableTop": "table top",
    "GarbageCan": "garbage can", "Microwave": "microwave", "Fridge": "fridge",
    "Cabinet": "cabinet",
}
PLURAL: dict[str, str] = {
    "Spoon": "spoons", "Potato": "potatoes", "Fork": "forks", "Plate": "plates", "Egg": "eggs",
    "Tomato": "tomatoes", "Bowl": "bowls", "Lettuce": "heads of lettuce", "Apple": "apples",
    "Knife": "knives", "Container": "containers", "Bread": "loaves of bread", "Mug": "mugs",
    "Sink": "sinks", "StoveBurner": "stove burners", "TableTop": "table tops",
    "GarbageCan": "garbage cans", "Microwave": "microwaves", "Fridge": "fridges",
    "Cabinet": "cabinets",
}


#: EQA V1's furniture classes in the generated houses (hiprl.sim.house_layout sizes, colours
#: and places each of them).
EQA_OBJECT_CLASSES: tuple[str, ...] = (
    "sofa", "ottoman", "bed", "piano", "television", "tv_stand", "refrigerator", "dishwasher",
    "range_oven", "table", "chair", "sink", "toilet", "bathtub", "shower", "dresser", "desk",
    "bookshelf", "wardrobe_cabinet", "washer", "fireplace", "gym_equipment", "car", "plant",
    "loudspeaker", "dressing_table", "shoes_cabinet", "towel_rack", "water_dispenser",
)
#: The class of a house's doorway frames: EQA's planner goal looks through them.
DOORWAY = "doorway"


@dataclass(frozen=True)
class Vocabulary:
    """The classes one kind of scene is described in, as perception, knowledge and planning use them."""

    name: str
    object_classes: tuple[str, ...]  # things that can be picked up and put (IQUAD's small objects)
    receptacle_classes: tuple[str, ...]  # places to go to, look at and into
    openable: frozenset[str]
    can_contain: Mapping[str, frozenset[str]]  # receptacle class -> object classes it can hold

    @property
    def classes(self) -> tuple[str, ...]:
        return self.object_classes + self.receptacle_classes


IQUAD = Vocabulary("iquad", SMALL_OBJECT_CLASSES, IQUAD_RECEPTACLE_CLASSES, OPENABLE_CLASSES, CAN_CONTAIN)
EQA = Vocabulary("eqa", (), EQA_OBJECT_CLASSES + (DOORWAY,), frozenset(), {})


def class_of_instance(instance_id: str) -> str | None:
    """The class a simulator id stands for, in the vocabulary of its scene: IQUAD's for a
    kitchen's ("Cabinet|+00.68|+02.02|-02.46" -> Cabinet, "Mug|1" -> Mug), EQA's for a house's
    ("sofa|1" -> sofa, "doorway|2" -> doorway); None for a class outside both."""
    name = instance_id.split("|", 1)[0]
    if name in SMALL_OBJECT_CLASSES or name in EQA.receptacle_classes:
        return name
    return AI2THOR_TO_IQUAD.get(name)


def iquad_class(ai2thor_class: str) -> str:
    """IQUAD receptacle class of an AI2-THOR receptacle class."""
    try:
        return AI2THOR_TO_IQUAD[ai2thor_class]
    except KeyError:
        raise ValueError(f"no IQUAD class for AI2-THOR receptacle class {ai2thor_class!r}") from None


def can_contain(receptacle_class: str, object_class: str) -> bool:
    """Whether a receptacle of this IQUAD (or AI2-THOR) class can hold the object class; an
    EQA class holds nothing."""
    if receptacle_class in EQA.receptacle_classes:
        return False
    return object_class in CAN_CONTAIN[AI2THOR_TO_IQUAD.get(receptacle_class, receptacle_class)]
