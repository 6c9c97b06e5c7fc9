"""Value types of the simulator interface, shared by every backend.

World frame: AI2-THOR's. x and z span the floor, y is height, in metres.
An agent heading (`rotation`) of 0 degrees faces +z, 90 faces +x (clockwise
seen from above). `horizon` is the camera pitch in degrees, positive looking
down, one of -30, 0, 30, 60. Depth images hold metres along the camera's
optical axis (z-depth), not along each ray.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

NAVIGATION_ACTIONS: tuple[str, ...] = ("MoveAhead", "RotateLeft", "RotateRight", "LookUp", "LookDown")
INTERACTION_ACTIONS: tuple[str, ...] = ("OpenObject", "CloseObject", "PickupObject", "PutObject")
ACTIONS: tuple[str, ...] = NAVIGATION_ACTIONS + INTERACTION_ACTIONS

GRID_SIZE = 0.25  # metres a MoveAhead travels; the reachable floor is on this grid
ROTATION_STEP = 90  # degrees a RotateLeft/RotateRight turns
HORIZONS: tuple[int, ...] = (-30, 0, 30, 60)
FIELD_OF_VIEW = 60.0  # vertical, degrees
INTERACTION_DISTANCE = 1.5  # metres: the furthest an object can be to be interacted with
CAMERA_HEIGHT = 1.5  # metres above the floor

#: What a simulator can render. `rgb_hires` is the camera's view at `hires_scale` times its
#: resolution, for a detector that reads finer detail than the agent's own image holds (the
#: paper's detectors saw AI2-THOR's 300x300 frames); the other modalities stay at the camera's.
MODALITIES: tuple[str, ...] = ("rgb", "depth", "segmentation", "rgb_hires")


@dataclass(frozen=True)
class Action:
    """One primitive action. Interactions name their target by object id, or, as
    AI2-THOR's image-point interactions do, by `point`: (x, y) in the current
    image, each in [0, 1], x rightwards and y downwards, the target being
    whatever the view shows there. PutObject's target is the receptacle that
    receives the held object."""

    name: str
    object_id: str | None = None
    point: tuple[float, float] | None = None


@dataclass(frozen=True)
class AgentPose:
    x: float
    z: float
    rotation: int  # 0, 90, 180, 270
    horizon: int  # one of HORIZONS

    @property
    def cell(self) -> tuple[int, int]:
        """Integer grid cell of the position (x, z divided by GRID_SIZE)."""
        return round(self.x / GRID_SIZE), round(self.z / GRID_SIZE)


@dataclass(frozen=True)
class ObjectState:
    """Ground truth for one object, receptacle or small object alike.

    `box_min`/`box_max` bound it in the world frame; `parent` is the id of the
    receptacle it is in or on (None for receptacles); `visible` means it is in
    view, unoccluded and within INTERACTION_DISTANCE of the camera, as
    AI2-THOR's `visible` flag means.
    """

    object_id: str
    object_type: str  # AI2-THOR class: Cabinet, Drawer, CounterTop, Mug, ...
    iquad_type: str  # IQUAD class: Cabinet, TableTop, Mug, ...
    position: tuple[float, float, float]
    box_min: tuple[float, float, float]
    box_max: tuple[float, float, float]
    is_receptacle: bool
    openable: bool
    is_open: bool
    pickupable: bool
    parent: str | None
    contents: tuple[str, ...]
    visible: bool
    distance: float  # from the camera, metres


@dataclass(frozen=True)
class SceneMetadata:
    """The true state of the scene, for GT modes, oracles and answers."""

    scene: str
    agent: AgentPose
    held_object: str | None
    objects: tuple[ObjectState, ...]

    def object(self, object_id: str) -> ObjectState:
        for obj in self.objects:
            if obj.object_id == object_id:
                return obj
        raise KeyError(f"no object {object_id!r} in {self.scene}")


@dataclass
class Observation:
    """What the agent perceives after a step. Only the modalities that were
    asked for are rendered; the others are None.

    `segmentation` holds per-pixel indices into `instance_ids` (index 0 is
    background: walls, floor, anything that is not an object).
    """

    pose: AgentPose
    rgb: np.ndarray | None = None  # (H, W, 3) uint8
    rgb_hires: np.ndarray | None = None  # (s*H, s*W, 3) uint8, s the simulator's hires_scale
    depth: np.ndarray | None = None  # (H, W) float32 metres
    segmentation: np.ndarray | None = None  # (H, W) int32
    instance_ids: tuple[str, ...] = ("",)
    held_object: str | None = None


@dataclass
class StepResult:
    """AI2-THOR's lastActionSuccess / errorMessage, with the new observation."""

    observation: Observation
    success: bool
    error: str = ""
    info: dict = field(default_factory=dict)
