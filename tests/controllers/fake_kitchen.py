"""A tiny stand-in for the kitchen simulator: a real room's layout, boxes for
everything, ray-cast depth and masks, AI2-THOR's movement and interaction
rules in their simplest form. It exercises the controllers' logic in
milliseconds; the end-to-end tests use the real simulator."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from hiprl.ontology import IQUAD, Vocabulary
from hiprl.perception.geometry import camera_axes, project
from hiprl.sim.layout import load_layout
from hiprl.sim.types import (
    CAMERA_HEIGHT,
    GRID_SIZE,
    HORIZONS,
    INTERACTION_DISTANCE,
    AgentPose,
    Observation,
    StepResult,
)

SIZE = 48
FOCAL = SIZE / 2 / math.tan(math.radians(30))
OBJECT_SIZE = 0.1


@dataclass
class FakeKitchen:
    vocabulary: ClassVar[Vocabulary] = IQUAD
    scene: str
    contents: dict[str, str] = field(default_factory=dict)  # small object id -> receptacle id
    start: AgentPose | None = None
    open_at_start: frozenset[str] = frozenset()  # receptacles whose doors an episode starts open

    def __post_init__(self):
        self.layout = load_layout(self.scene)
        self.intrinsics = (FOCAL, FOCAL, SIZE / 2, SIZE / 2)
        self.specs = {r.object_id: r for r in self.layout.receptacles}
        self.steps = 0

    # --- state -----------------------------------------------------------------------

    def reset(self, seed: int, pose: AgentPose | None = None, modalities=()) -> Observation:
        x, z = self.layout.floor[len(self.layout.floor) // 2]
        self.pose = pose or self.start or AgentPose(float(x), float(z), 0, 0)
        self.opened: set[str] = set(self.open_at_start)
        self.where = dict(self.contents)
        self.held: str | None = None
        self.steps = 0
        return self.observe(modalities or ())

    def object_box(self, object_id: str) -> tuple[np.ndarray, np.ndarray]:
        spec = self.specs[self.where[object_id]]
        slot = np.array(spec.slots[sorted(o for o, r in self.where.items() if r == spec.object_id).index(object_id)
                                   % len(spec.slots)])
        return slot - [OBJECT_SIZE / 2, 0, OBJECT_SIZE / 2], slot + [OBJECT_SIZE / 2, OBJECT_SIZE, OBJECT_SIZE / 2]

    def boxes(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        boxes = {}
        for spec in self.layout.receptacles:
            low, high = np.array(spec.box_min), np.array(spec.box_max)
            if spec.openable and spec.object_id in self.opened:
                high = high.copy()
                high[1] = low[1] + 0.02  # an open receptacle shows its floor and what is on it
            boxes[spec.object_id] = (low, high)
        for object_id, receptacle in self.where.items():
            if not self.specs[receptacle].openable or receptacle in self.opened:
                boxes[object_id] = self.object_box(object_id)
        return boxes

    # --- rendering ---------------------------------------------------------------------

    def observe(self, modalities=()) -> Observation:
        observation = Observation(pose=self.pose, held_object=self.held)
        if not {"depth", "segmentation"} & set(modalities):
            return observation
        fx, fy, cx, cy = self.intrinsics
        rows, cols = np.mgrid[0:SIZE, 0:SIZE]
        origin, right, up, forward = camera_axes(self.pose)
        dirs = (((cols + 0.5 - cx) / fx)[..., None] * right + (-(rows + 0.5 - cy) / fy)[..., None] * up
                + forward).reshape(-1, 3)
        depth = np.full(len(dirs), 20.0)
        label = np.zeros(len(dirs), dtype=np.int32)
        boxes = self.boxes()
        x0, z0, x1, z1 = self.layout.bounds
        with np.errstate(divide="ignore", invalid="ignore"):
            walls = np.array([[x0, 0, z0], [x1, 3.0, z1]])
            t_exit = np.nanmin(np.maximum((walls[0] - origin) / dirs, (walls[1] - origin) / dirs), axis=1)
            depth = np.minimum(depth, t_exit)
            for index, (low, high) in enumerate(boxes.values(), start=1):
                t0, t1 = (low - origin) / dirs, (high - origin) / dirs
                near = np.nanmax(np.minimum(t0, t1), axis=1)
                far = np.nanmin(np.maximum(t0, t1), axis=1)
                hit = (near <= far) & (near > 0) & (near < depth)
                depth[hit], label[hit] = near[hit], index
        observation.depth = depth.reshape(SIZE, SIZE).astype(np.float32)
        observation.segmentation = label.reshape(SIZE, SIZE)
        observation.instance_ids = ("",) + tuple(boxes)
        return observation

    def metadata(self):
        return None

    def teleport(self, pose: AgentPose) -> bool:
        self.pose = pose
        return True

    # --- acting --------------------------------------------------------------------------

    def _reachable(self, object_id: str) -> str:
        if object_id in self.specs:
            low, high = np.array(self.specs[object_id].box_min), np.array(self.specs[object_id].box_max)
        elif object_id in self.boxes():
            low, high = self.boxes()[object_id]
        else:
            return "not visible"
        centre = (low + high) / 2
        eye = np.array([self.pose.x, CAMERA_HEIGHT, self.pose.z])
        gap = np.maximum(np.maximum(low - eye, eye - high), 0)
        if np.linalg.norm(gap) > INTERACTION_DISTANCE:
            return "out of reach"
        _, _, depth = project(centre[None], self.pose, self.intrinsics)
        return "" if depth[0] > 0 else "not visible"

    def _object_at(self, point: tuple[float, float]) -> str | None:
        """What the current view shows at an image point (x, y in [0, 1]), as AI2-THOR's
        image-point interactions resolve their target."""
        observation = self.observe(("segmentation",))
        row, col = min(int(point[1] * SIZE), SIZE - 1), min(int(point[0] * SIZE), SIZE - 1)
        return observation.instance_ids[observation.segmentation[row, col]] or None

    def step(self, action, modalities=()) -> StepResult:
        self.steps += 1
        name, target = action.name, action.object_id
        error = ""
        if action.point is not None:
            target = self._object_at(action.point)
            if target is None:
                return StepResult(self.observe(modalities), success=False, error="no object at that point")
        if name == "MoveAhead":
            dx, dz = {0: (0, 1), 90: (1, 0), 180: (0, -1), 270: (-1, 0)}[self.pose.rotation]
            x, z = self.pose.x + dx * GRID_SIZE, self.pose.z + dz * GRID_SIZE
            if (round(x / GRID_SIZE), round(z / GRID_SIZE)) in self.layout.cells:
                self.pose = AgentPose(x, z, self.pose.rotation, self.pose.horizon)
            else:
                error = "blocked"
        elif name in ("RotateLeft", "RotateRight"):
            turn = 90 if name == "RotateRight" else -90
            self.pose = AgentPose(self.pose.x, self.pose.z, (self.pose.rotation + turn) % 360, self.pose.horizon)
        elif name in ("LookUp", "LookDown"):
            horizon = self.pose.horizon + (30 if name == "LookDown" else -30)
            if horizon in HORIZONS:
                self.pose = AgentPose(self.pose.x, self.pose.z, self.pose.rotation, horizon)
            else:
                error = "cannot look further"
        elif name in ("OpenObject", "CloseObject"):
            error = self._reachable(target)
            if not error and (target not in self.specs or not self.specs[target].openable):
                error = "not openable"
            if not error and (target in self.opened) == (name == "OpenObject"):
                error = "already open" if name == "OpenObject" else "already closed"
            if not error:
                (self.opened.add if name == "OpenObject" else self.opened.discard)(target)
        elif name == "PickupObject":
            error = "hands full" if self.held else "not pickupable" if target in self.specs else self._reachable(target)
            if not error:
                self.held = target
                del self.where[target]
        elif name == "PutObject":
            spec = self.specs.get(target)
            error = ("nothing held" if self.held is None else "not a receptacle" if spec is None
                     else self._reachable(target))
            if not error and spec.openable and target not in self.opened:
                error = "receptacle closed"
            if not error and sum(r == target for r in self.where.values()) >= spec.capacity:
                error = "receptacle full"
            if not error:
                self.where[self.held] = target
                self.held = None
        else:
            raise ValueError(f"unknown action {name!r}")
        return StepResult(self.observe(modalities), success=not error, error=error)
