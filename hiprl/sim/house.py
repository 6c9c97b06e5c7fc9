"""The house simulator: one of the generated multi-room houses in MuJoCo, by AI2-THOR's rules.

A HouseSimulator is a KitchenSimulator whose scene is a house (hiprl.sim.house_layout) instead
of a kitchen: it keeps the kitchens' agent rules (0.25 m MoveAhead onto reachable cells only,
90 degree turns, horizons -30..60, every action one step, the same failure reasons), their
cameras (RGB, z-depth and instance masks rendered only when asked, by OpenGL or ray casting)
and their visibility rule, and replaces the scene, the episode and the metadata:
- the house's receptacles (hiprl.sim.house_layout: its large objects, then its doorways' frames,
  the landmarks the planning agent goes to and looks at) are fixed, in the place of a kitchen's:
  instance i of a segmentation is the layout's i-th receptacle, so the furniture keeps its
  indices and the frames ("doorway|k") come after it (index 0: walls, floors, ceiling);
  OpenObject on one fails with "not openable" and PickupObject with "not pickupable";
- there are no small objects, so an episode (`reset(seed)`) is the house and a start pose:
  the seeded reachable pose of hiprl.sim.spawn.start_pose, or the one given (EQA's start
  10 actions from its subject is hiprl.sim.house_layout.start_pose_near);
- metadata lists every object as a HouseObjectState: its EQA class, colour name and room, its
  box, and whether it is visible (in view, unoccluded, within 1.5 m). Door frames are not listed:
  EQA asks about the furniture only, and its answers come from here.
Same house and seed, same episode.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from hiprl.ontology import EQA, Vocabulary
from hiprl.sim.house_layout import HouseLayout, HouseObjectState, load_house
from hiprl.sim.house_model import build_house_model
from hiprl.sim.kitchen import (
    DEFAULT_HEIGHT,
    DEFAULT_HIRES_SCALE,
    DEFAULT_WIDTH,
    KitchenSimulator,
    box_distance,
)
from hiprl.sim.types import CAMERA_HEIGHT, AgentPose, Observation, SceneMetadata


class HouseSimulator(KitchenSimulator):
    #: The classes its houses are labelled in: EQA's furniture and doorways.
    vocabulary: Vocabulary = EQA

    def __init__(self, scene: str | HouseLayout = "house-train-0", width: int = DEFAULT_WIDTH,
                 height: int = DEFAULT_HEIGHT, modalities: Sequence[str] = ("depth", "segmentation"),
                 seg_backend: str = "gl", hires_scale: int = DEFAULT_HIRES_SCALE):
        """`scene`: a house's name (house-train-0..647, house-unseen-0..67) or its layout."""
        layout = scene if isinstance(scene, HouseLayout) else load_house(scene)
        self._configure(width, height, modalities, seg_backend, hires_scale)
        self.appearance = "house"  # each room's own floor and walls, each object its colour
        self._load(layout, build_house_model(layout), layout.receptacles)
        self._instance_ids = ("",) + tuple(self._receptacles)  # fixed: a house spawns no small objects
        mujoco.mj_kinematics(self.model, self.data)

    def reset(self, seed: int, pose: AgentPose | None = None, modalities: Sequence[str] | None = None) -> Observation:
        """Start episode `seed`: the agent at `pose` (default: the seeded start pose), and observe
        the asked modalities (None: the constructor's, (): none)."""
        return self._enter(self._episode_start(seed, pose), modalities)

    def metadata(self) -> SceneMetadata:
        """The true house: every object (not the door frames) with its class, colour, room and
        visibility from the current view."""
        in_reach, _ = self._visibility()
        eye = np.array([self._pose.x, CAMERA_HEIGHT, self._pose.z])
        states = []
        for index, obj in enumerate(self.layout.objects, start=1):
            lo, hi = np.array(obj.box_min), np.array(obj.box_max)
            states.append(HouseObjectState(obj.object_id, obj.object_type, obj.object_type, obj.center, obj.box_min,
                                           obj.box_max, False, False, False, False, None, (), bool(in_reach[index]),
                                           box_distance(eye, lo, hi), obj.colour, obj.room,
                                           self.layout.room(obj.room).room_type))
        return SceneMetadata(self.layout.scene, self._pose, None, tuple(states))
