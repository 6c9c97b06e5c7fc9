"""The kinds of scenes the perception dataset renders, and what the dataset needs to know of each.

The frame planner (hiprl.perception.dataset) is the same for every kind; a `SceneFamily` is what
differs: which scenes each split takes, how a scene's layout is loaded, which poses look at its
objects, whether anything opens or takes other looks, the vocabulary its pixels are labelled in,
and mode=dataset's defaults. A simulator renders the family of its vocabulary
(`family_of_simulator`): the kitchens for IQUAD, the houses for EQA.

- KITCHENS (hiprl.sim.kitchen): IQUAD's split, FloorPlan6..30 for train and val, the unseen
  FloorPlan1..5 for test. A quarter of the frames are taken at a receptacle's opening pose (the
  layout's, where an agent looks into it), and half of all frames first open a receptacle in
  view and in reach. Train frames show each room in several looks (materials and lights).
- HOUSES (hiprl.sim.house_layout): EQA's split, the training houses house-train-0..647 for
  train and val (the first `train_rooms` of them), the unseen house-unseen-0..67 for test. Half
  of the frames are taken at a pose that sees one of the house's objects (`viewing_poses`):
  random poses in a house often face a bare wall or floor. Nothing in a house opens, and a
  house has one look. A house spawns nothing, so the spawn seed a frame records changes
  nothing in it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from hiprl.errors import ConfigError
from hiprl.ontology import EQA, IQUAD, Vocabulary
from hiprl.perception.labels import simulator_vocabulary
from hiprl.sim.house_layout import HOUSE_SPLITS, HouseLayout, house_name, load_house, viewing_poses
from hiprl.sim.layout import SCENES, TEST_SCENES, TRAIN_SCENES, RoomLayout, load_layout
from hiprl.sim.types import AgentPose

DATASET_COMMAND = "python -m hiprl mode=dataset"
#: A scene's poses that look at one of its things: (the thing's id, the pose).
LookingPoses = tuple[tuple[str, AgentPose], ...]


@dataclass(frozen=True, eq=False)
class SceneFamily:
    """What the perception dataset needs to know of one kind of scene."""

    name: str  # what messages call its scenes: "rooms", "houses"
    vocabulary: Vocabulary  # the classes its pixels are labelled in
    scenes: tuple[str, ...]  # every scene, in the order `mode.rooms` is recorded
    train_scenes: tuple[str, ...]  # the train and val frames' scenes, in frame order
    test_scenes: tuple[str, ...]  # the test frames', never trained on
    naming: str  # how its scenes are named, for messages
    load_layout: Callable[[str], RoomLayout]
    looking_poses: Callable[[RoomLayout], LookingPoses]
    looking_share: float  # of frames taken at one of the looking poses
    open_share: float  # of frames for which an openable receptacle in view and in reach is opened
    dresses_looks: bool  # its simulator dresses a scene in other looks (`look=k`)
    dataset_command: str  # the command line that makes its dataset
    defaults: Mapping[str, Any]  # mode=dataset's options left unset (null) take these

    def split_scenes(self, split: str) -> tuple[str, ...]:
        """The scenes of a dataset split (train, val or test)."""
        return self.test_scenes if split == "test" else self.train_scenes


def _opening_poses(layout: RoomLayout) -> LookingPoses:
    return tuple((spec.object_id, spec.opening_pose) for spec in layout.receptacles)


def _viewing_poses(layout: HouseLayout) -> LookingPoses:
    return tuple((obj.object_id, pose) for obj in layout.objects for pose in viewing_poses(layout, obj.object_id))


KITCHENS = SceneFamily(
    name="rooms", vocabulary=IQUAD, scenes=SCENES, train_scenes=TRAIN_SCENES, test_scenes=TEST_SCENES,
    naming="rooms are FloorPlan1..FloorPlan30", load_layout=load_layout, looking_poses=_opening_poses,
    looking_share=0.25, open_share=0.5, dresses_looks=True, dataset_command=DATASET_COMMAND,
    # 25 rooms x 1200 = 30,000 train frames; 1,000 val; 5 x 200 = 1,000 test
    defaults={"frames_per_room": 1200, "val_frames_per_room": 40, "test_frames_per_room": 200,
              "looks_per_room": 16, "train_rooms": None},
)

_TRAIN_HOUSES = tuple(house_name("train", index) for index in range(HOUSE_SPLITS["train"]))
_UNSEEN_HOUSES = tuple(house_name("unseen", index) for index in range(HOUSE_SPLITS["unseen"]))
HOUSES = SceneFamily(
    name="houses", vocabulary=EQA, scenes=_TRAIN_HOUSES + _UNSEEN_HOUSES, train_scenes=_TRAIN_HOUSES,
    test_scenes=_UNSEEN_HOUSES,
    naming=f"houses are house-train-0..{len(_TRAIN_HOUSES) - 1} and house-unseen-0..{len(_UNSEEN_HOUSES) - 1}",
    load_layout=load_house, looking_poses=_viewing_poses, looking_share=0.5, open_share=0.0,
    dresses_looks=False, dataset_command=f"{DATASET_COMMAND} simulator=house",
    # 250 houses x 120 = 30,000 train frames; 250 x 4 = 1,000 val; 68 x 15 = 1,020 test
    defaults={"frames_per_room": 120, "val_frames_per_room": 4, "test_frames_per_room": 15,
              "looks_per_room": 1, "train_rooms": 250},
)

#: The scene family of each vocabulary, by the vocabulary's name.
SCENE_FAMILIES: dict[str, SceneFamily] = {family.vocabulary.name: family for family in (KITCHENS, HOUSES)}


def family_of_vocabulary(vocabulary: Vocabulary) -> SceneFamily:
    family = SCENE_FAMILIES.get(vocabulary.name)
    if family is None:
        raise ConfigError(f"no perception scenes are labelled in {vocabulary.name.upper()}'s classes "
                          f"(scene families: {', '.join(SCENE_FAMILIES)})")
    return family


def family_of_simulator(simulator: Mapping[str, Any]) -> SceneFamily:
    """The scene family a simulator config node (its `_target_` and options) renders."""
    target = simulator.get("_target_")
    if not isinstance(target, str):
        raise ConfigError(f"the simulator config names no _target_ (got {target!r})")
    return family_of_vocabulary(simulator_vocabulary(target))
