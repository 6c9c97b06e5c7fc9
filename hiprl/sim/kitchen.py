"""The kitchen simulator: one of the 30 rooms in MuJoCo, played by AI2-THOR's rules.

Rules (AI2-THOR's):
- MoveAhead moves 0.25 m along the heading, only onto reachable floor cells
  (else it fails with "blocked"); RotateLeft/RotateRight turn 90 degrees;
  LookUp/LookDown change the horizon by 30 degrees within {-30, 0, 30, 60}
  (beyond that they fail with "horizon limit").
- OpenObject, CloseObject, PickupObject and PutObject name an object id, or
  an image point (x, y in [0, 1]) whose target is what the current view shows
  there, as AI2-THOR's image-point interactions do (PutObject names the
  receptacle receiving the held object). They need the
  object visible: in the agent's segmentation image (at the simulator's
  resolution) and within INTERACTION_DISTANCE (1.5 m), measured on the floor
  plane from the agent to the nearest pixel of the object -- the data's opening
  poses stand up to 1.5 m away on the floor but up to 1.9 m in 3D. An object in
  the image but farther fails with "out of reach", one not in the image with
  "not visible".
- Failure reasons: "blocked", "horizon limit", "unknown action", "unknown
  object", "no object id", "no object at that point", "name the target by
  object id or by image point, not both", "not visible", "out of reach",
  "not openable", "already open", "already closed", "not pickupable",
  "hands full", "nothing held", "not a receptacle", "closed", "cannot
  contain", "receptacle full". An action that is not an `Action` with a string name
  raises ValueError (a programming error, not a move in the game).
- One object is held at a time; a held object is not drawn until put (the
  metadata lists it at the camera, with no parent). Every primitive action,
  failed or not, is one step.

Observations render only the modalities asked for; a step with modalities=()
renders nothing and costs microseconds. Depth and segmentation come from the
OpenGL renderer (`seg_backend="gl"`, the default: one frame gives both) or from
ray casting with mj_multiRay (`"raycast"`: no OpenGL, but 10 to 20 times slower on
these rooms, see benchmarks/sim); RGB always from the OpenGL renderer
(MUJOCO_GL=egl, Mesa's software EGL where there is no GPU). `rgb_hires` is RGB at
`hires_scale` times the resolution, from a renderer of its own, so that asking for it leaves
every other modality's pixels and cost as they are.

Appearance (hiprl.sim.appearance): "varied", the default, gives every room its own
materials and lights, drawn from its name, and every episode's small objects their own
colour and size (up to SIZE_VARIATION larger than their class); "uniform" is one palette for
all rooms and class colours and sizes. Depth and segmentation ignore colour either way.
`look` k > 0 dresses a room in another drawn look (the perception dataset's variety); episodes
use look 0, the room's own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Self

import mujoco
import numpy as np

from hiprl.ontology import IQUAD, Vocabulary, can_contain
from hiprl.sim.appearance import APPEARANCES, object_tint, room_appearance
from hiprl.sim.layout import DIRECTIONS, RoomLayout, load_layout
from hiprl.sim.model import MAX_RESOLUTION, PARKED, UNIFORM_APPEARANCE, RoomModel, build_room_model, to_mj
from hiprl.sim.render import GLRenderer, RayCaster, camera_basis, intrinsics, pixel_rays
from hiprl.sim.spawn import SIZE_VARIATION, SpawnedObject, spawn_objects, start_pose
from hiprl.sim.types import (
    ACTIONS,
    CAMERA_HEIGHT,
    GRID_SIZE,
    HORIZONS,
    INTERACTION_DISTANCE,
    MODALITIES,
    ROTATION_STEP,
    Action,
    AgentPose,
    ObjectState,
    Observation,
    SceneMetadata,
    StepResult,
)

DEFAULT_WIDTH = DEFAULT_HEIGHT = 64  # benchmarks/sim: ~4x the steps/s of 128 x 128, small objects still seen
DEFAULT_HIRES_SCALE = 2  # rgb_hires at 128 x 128: thin objects a few pixels across instead of one
SEG_BACKENDS = ("raycast", "gl")


@dataclass
class _SmallObject:
    spawned: SpawnedObject
    mocap: int
    instance: int
    parent: str | None  # None while held
    slot: int  # slot index in the parent's slots


class KitchenSimulator:
    #: The classes its scenes are labelled in (ids name AI2-THOR classes, mapped onto IQUAD's).
    vocabulary: Vocabulary = IQUAD

    def __init__(self, scene: str = "FloorPlan1", width: int = DEFAULT_WIDTH, height: int = DEFAULT_HEIGHT,
                 modalities: Sequence[str] = ("depth", "segmentation"), seg_backend: str = "gl",
                 appearance: str = "varied", look: int = 0, hires_scale: int = DEFAULT_HIRES_SCALE):
        if appearance not in APPEARANCES:
            raise ValueError(f"unknown appearance {appearance!r}; choose one of {APPEARANCES}")
        if look and appearance != "varied":
            raise ValueError(f"look={look!r} needs appearance='varied' (the uniform palette has one look)")
        layout = load_layout(scene)
        self._configure(width, height, modalities, seg_backend, hires_scale)
        self.appearance = appearance
        self._load(layout, build_room_model(layout, room_appearance(scene, look) if appearance == "varied"
                                            else UNIFORM_APPEARANCE), layout.receptacles)

    def _configure(self, width: int, height: int, modalities: Sequence[str], seg_backend: str,
                   hires_scale: int) -> None:
        """Check and keep the camera's settings (before any model is built: a bad one costs nothing)."""
        for name, value in (("width", width), ("height", height)):
            if not isinstance(value, (int, np.integer)) or not 1 <= value <= MAX_RESOLUTION:
                raise ValueError(f"{name} must be an integer in 1..{MAX_RESOLUTION}, got {value!r}")
        largest = MAX_RESOLUTION // max(int(width), int(height))
        if isinstance(hires_scale, bool) or not isinstance(hires_scale, (int, np.integer)) or not (
                1 <= hires_scale <= largest):
            raise ValueError(f"hires_scale must be an integer in 1..{largest} (rgb_hires at most "
                             f"{MAX_RESOLUTION} pixels a side), got {hires_scale!r}")
        self.hires_scale = int(hires_scale)
        if seg_backend not in SEG_BACKENDS:
            raise ValueError(f"unknown seg_backend {seg_backend!r}; choose one of {SEG_BACKENDS}")
        self.modalities = self._checked_modalities(modalities)
        self.width, self.height = int(width), int(height)
        self.seg_backend = seg_backend

    def _load(self, layout: RoomLayout, room: RoomModel, fixed_objects: Sequence) -> None:
        """Take up a scene: its layout, its built model and the fixed objects (receptacles, or a
        house's furniture) that are its first segmentation instances, in order; no episode yet."""
        self.layout = layout
        self._room = room
        self.model = room.model
        self.data = mujoco.MjData(self.model)
        self._raycaster = RayCaster(self.model, room.geom_instance)
        self._gl: GLRenderer | None = None
        self._gl_hires: GLRenderer | None = None
        self._receptacles = {spec.object_id: spec for spec in fixed_objects}
        self._instance_ids: tuple[str, ...] = ("",)
        self._objects: dict[str, _SmallObject] = {}
        self._open: dict[str, bool] = {}
        self._pose = AgentPose(0.0, 0.0, 0, 0)
        self._held: str | None = None
        self._seed: int | None = None
        self._view: tuple[np.ndarray, np.ndarray] | None = None  # (depth, segmentation) of the current state
        self._synced = False
        self._floor_scale_cache: tuple[tuple, np.ndarray] | None = None
        self.steps = 0

    # -- public API -------------------------------------------------------------

    @property
    def intrinsics(self) -> tuple[float, float, float, float]:
        """(fx, fy, cx, cy) of the depth/segmentation/RGB camera at the current resolution."""
        return intrinsics(self.width, self.height)

    @property
    def pose(self) -> AgentPose:
        return self._pose

    @property
    def held_object(self) -> str | None:
        return self._held

    def reset(self, seed: int, pose: AgentPose | None = None, modalities: Sequence[str] | None = None) -> Observation:
        """Start episode `seed`: doors closed, objects spawned for (room, seed), agent at `pose`
        (default: the seeded start pose), and observe the asked modalities (None: the
        constructor's, (): none). With the varied appearance, each object is drawn its own
        size and colour, in the compiled model (no rebuild)."""
        varied = self.appearance == "varied"
        spawned = spawn_objects(self.layout, seed, SIZE_VARIATION if varied else 0.0)
        start = self._episode_start(seed, pose)
        self.data.qpos[:] = 0
        self._open = {rid: False for rid in self._room.mechanisms}
        self.data.mocap_pos[:] = PARKED
        self._room.restore_class_shapes()
        next_free = {object_type: 0 for object_type in self._room.pool}
        self._objects = {}
        for obj in spawned:
            k = next_free[obj.object_type]
            next_free[obj.object_type] += 1
            mocap = self._room.pool[obj.object_type][k]
            self._objects[obj.object_id] = _SmallObject(obj, mocap, self._room.pool_instances[mocap], obj.parent, obj.slot)
            angle = math.radians(obj.rotation)
            self.data.mocap_quat[mocap] = (math.cos(angle / 2), 0, 0, math.sin(angle / 2))
            if varied:
                self._room.shape_instance(mocap, obj.scale, object_tint(self.layout.scene, seed, obj.object_id))
        self._instance_ids = ("",) + tuple(self._receptacles) + tuple(self._pool_ids())
        return self._enter(start, modalities)

    def _episode_start(self, seed: int, pose: AgentPose | None) -> AgentPose:
        """Episode `seed`'s start pose (the given one, else the seeded one), checked reachable."""
        start = start_pose(self.layout, seed) if pose is None else pose
        if not self._valid_pose(start):
            raise ValueError(f"pose {start} is not a reachable pose in {self.layout.scene}")
        self._seed = seed
        return start

    def _enter(self, start: AgentPose, modalities: Sequence[str] | None) -> Observation:
        """The agent at `start`, empty-handed, no step taken: the episode's first observation."""
        self._pose, self._held, self.steps = start, None, 0
        self._changed()
        return self.observe(modalities)

    def step(self, action: Action, modalities: Sequence[str] | None = None) -> StepResult:
        """Apply one primitive action; observe the asked modalities (None: the constructor's, (): none)."""
        if not isinstance(action, Action) or not isinstance(action.name, str):
            raise ValueError(f"an action must be an Action with a string name, got {action!r}")  # noqa: TRY004 (documented)
        if self._seed is None:
            raise RuntimeError("call reset(seed) before step()")
        wanted = self.modalities if modalities is None else self._checked_modalities(modalities)
        self.steps += 1
        error = self._apply(action)
        return StepResult(self.observe(wanted), not error, error, {"steps": self.steps})

    def observe(self, modalities: Sequence[str] | None = None) -> Observation:
        wanted = self.modalities if modalities is None else self._checked_modalities(modalities)
        observation = Observation(pose=self._pose, instance_ids=self._instance_ids, held_object=self._held)
        if "depth" in wanted or "segmentation" in wanted:
            depth, segmentation = self._depth_and_segmentation()
            observation.depth = depth.copy() if "depth" in wanted else None
            observation.segmentation = segmentation.copy() if "segmentation" in wanted else None
        if "rgb" in wanted:
            self._sync()
            observation.rgb, _, _ = self._renderer().render(self.data, self._pose, self.width, self.height, False)
        if "rgb_hires" in wanted:
            self._sync()
            width, height = self.width * self.hires_scale, self.height * self.hires_scale
            observation.rgb_hires, _, _ = self._hires_renderer().render(self.data, self._pose, width, height, False)
        return observation

    def metadata(self) -> SceneMetadata:
        """The true scene: every receptacle and small object, with visibility from the current view."""
        in_reach, _ = self._visibility()
        eye = np.array([self._pose.x, CAMERA_HEIGHT, self._pose.z])
        states = []
        contents: dict[str, list[str]] = {rid: [] for rid in self._receptacles}
        for oid, obj in self._objects.items():
            if obj.parent is not None:
                contents[obj.parent].append(oid)
        for index, (rid, spec) in enumerate(self._receptacles.items(), start=1):
            lo, hi = np.array(spec.box_min), np.array(spec.box_max)
            states.append(ObjectState(rid, spec.object_type, spec.iquad_type, spec.center, spec.box_min, spec.box_max,
                                      True, spec.openable, self._open.get(rid, False), False, None,
                                      tuple(contents[rid]), bool(in_reach[index]), box_distance(eye, lo, hi)))
        for oid, obj in self._objects.items():
            # a held object is carried at the camera, not drawn, and has no parent
            position = self._object_position(obj) if obj.parent is not None else eye
            half = np.array(obj.spawned.size) / 2
            lo, hi = position - half, position + half
            states.append(ObjectState(oid, obj.spawned.object_type, obj.spawned.object_type, tuple(map(float, position)),
                                      tuple(map(float, lo)), tuple(map(float, hi)), False, False, False, True,
                                      obj.parent, (), bool(in_reach[obj.instance]), box_distance(eye, lo, hi)))
        return SceneMetadata(self.layout.scene, self._pose, self._held, tuple(states))

    def teleport(self, pose: AgentPose) -> bool:
        """Put the agent at a pose (for oracles and tests); False, and nothing moves, unless
        the cell is reachable, the rotation a multiple of 90 and the horizon one of HORIZONS."""
        if not self._valid_pose(pose):
            return False
        self._pose = AgentPose(float(pose.x), float(pose.z), int(pose.rotation) % 360, int(pose.horizon))
        self._view = None
        return True

    def close(self) -> None:
        for renderer in (self._gl, self._gl_hires):
            if renderer is not None:
                renderer.close()
        self._gl = self._gl_hires = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- actions ------------------------------------------------------------------

    def _apply(self, action: Action) -> str:
        name = action.name
        if name not in ACTIONS:
            return f"unknown action {name!r}; actions are {', '.join(ACTIONS)}"
        pose = self._pose
        if name == "MoveAhead":
            dx, dz = DIRECTIONS[pose.rotation]
            cell = (pose.cell[0] + dx, pose.cell[1] + dz)
            if cell not in self.layout.cells:
                return "blocked"
            self._move(AgentPose(cell[0] * GRID_SIZE, cell[1] * GRID_SIZE, pose.rotation, pose.horizon))
            return ""
        if name in ("RotateLeft", "RotateRight"):
            turn = ROTATION_STEP if name == "RotateRight" else -ROTATION_STEP
            self._move(AgentPose(pose.x, pose.z, (pose.rotation + turn) % 360, pose.horizon))
            return ""
        if name in ("LookUp", "LookDown"):
            horizon = pose.horizon + (30 if name == "LookDown" else -30)
            if horizon not in HORIZONS:
                return "horizon limit"
            self._move(AgentPose(pose.x, pose.z, pose.rotation, horizon))
            return ""
        if name == "PutObject" and self._held is None:
            return "nothing held"
        if action.object_id is not None and action.point is not None:
            return "name the target by object id or by image point, not both"
        target = self._object_at(action.point) if action.point is not None else action.object_id
        if not target:
            return "no object at that point" if action.point is not None else "no object id"
        if target not in self._receptacles and target not in self._objects:
            return "unknown object"
        if name in ("OpenObject", "CloseObject"):
            if target not in self._room.mechanisms:
                return "not openable"
            opening = name == "OpenObject"
            if self._open[target] == opening:
                return "already open" if opening else "already closed"
        elif name == "PickupObject":
            if target in self._receptacles:
                return "not pickupable"
            if self._held is not None:
                return "hands full"
        elif target not in self._receptacles:
            return "not a receptacle"
        error = self._reach_error(target)
        if error:
            return error
        if name in ("OpenObject", "CloseObject"):
            self._set_open(target, name == "OpenObject")
        elif name == "PickupObject":
            obj = self._objects[target]
            obj.parent = None
            self._held = target
            self.data.mocap_pos[obj.mocap] = PARKED
            self._changed()
        else:
            return self._put(target)
        return ""

    def _object_at(self, point: tuple[float, float]) -> str | None:
        """The id of what the current view shows at an image point (x, y in [0, 1]); None for
        background, a point outside the image or a malformed one."""
        try:
            x, y = (float(value) for value in point)
        except (TypeError, ValueError):
            return None
        if not (0.0 <= x <= 1.0 and 0.0 <= y <= 1.0):
            return None
        _, segmentation = self._depth_and_segmentation()
        row, col = min(int(y * self.height), self.height - 1), min(int(x * self.width), self.width - 1)
        return self._instance_ids[int(segmentation[row, col])] or None

    def _reach_error(self, object_id: str) -> str:
        in_reach, in_view = self._visibility()
        index = self._instance_index(object_id)
        if in_reach[index]:
            return ""
        return "out of reach" if in_view[index] else "not visible"

    def _put(self, receptacle_id: str) -> str:
        spec = self._receptacles[receptacle_id]
        if spec.openable and not self._open[receptacle_id]:
            return "closed"
        obj = self._objects[self._held]
        if not can_contain(spec.object_type, obj.spawned.object_type):
            return "cannot contain"
        taken = {o.slot for o in self._objects.values() if o.parent == receptacle_id}
        free = [i for i in range(spec.capacity) if i not in taken]
        if not free:
            return "receptacle full"
        obj.parent, obj.slot, self._held = receptacle_id, free[0], None
        self._place(obj)
        self._changed()
        return ""

    def _set_open(self, receptacle_id: str, opened: bool) -> None:
        mechanism = self._room.mechanisms[receptacle_id]
        self._open[receptacle_id] = opened
        self.data.qpos[mechanism.qpos_address] = mechanism.open_qpos if opened else 0.0
        if mechanism.slide is not None:  # a drawer's contents ride along
            for obj in self._objects.values():
                if obj.parent == receptacle_id:
                    self._place(obj)
        self._changed()

    def _move(self, pose: AgentPose) -> None:
        self._pose = pose
        self._view = None

    # -- state helpers ----------------------------------------------------------------

    def _object_position(self, obj: _SmallObject) -> np.ndarray:
        """THOR position of an object's centre, following an open drawer."""
        x, y, z = self._receptacles[obj.parent].slots[obj.slot]
        position = np.array([x, y + obj.spawned.size[1] / 2, z])
        mechanism = self._room.mechanisms.get(obj.parent)
        if mechanism is not None and mechanism.slide is not None and self._open[obj.parent]:
            position += mechanism.slide
        return position

    def _place(self, obj: _SmallObject) -> None:
        self.data.mocap_pos[obj.mocap] = to_mj(self._object_position(obj))

    def _pool_ids(self) -> list[str]:
        """Instance ids of the pool bodies in instance order: episode ids, '' for parked ones."""
        by_mocap = {obj.mocap: oid for oid, obj in self._objects.items()}
        order = sorted(self._room.pool_instances, key=self._room.pool_instances.get)
        return [by_mocap.get(mocap, "") for mocap in order]

    def _instance_index(self, object_id: str) -> int:
        if object_id in self._receptacles:
            return self._room.receptacle_instances[object_id]
        return self._objects[object_id].instance

    def _changed(self) -> None:
        self._synced = False
        self._view = None

    def _sync(self) -> None:
        if not self._synced:
            for obj in self._objects.values():
                if obj.parent is not None:
                    self._place(obj)
            mujoco.mj_kinematics(self.model, self.data)
            self._synced = True

    def _valid_pose(self, pose: AgentPose) -> bool:
        return (isinstance(pose, AgentPose) and pose.horizon in HORIZONS and int(pose.rotation) % 90 == 0
                and abs(pose.x / GRID_SIZE - round(pose.x / GRID_SIZE)) < 1e-6
                and abs(pose.z / GRID_SIZE - round(pose.z / GRID_SIZE)) < 1e-6 and pose.cell in self.layout.cells)

    @staticmethod
    def _checked_modalities(modalities: Sequence[str]) -> tuple[str, ...]:
        if isinstance(modalities, str):
            modalities = (modalities,)
        unknown = [m for m in modalities if m not in MODALITIES]
        if unknown:
            raise ValueError(f"unknown modality {unknown[0]!r}; choose from {MODALITIES}")
        return tuple(modalities)

    # -- perception ---------------------------------------------------------------------

    def _renderer(self) -> GLRenderer:
        if self._gl is None:
            self._gl = GLRenderer(self.model, self._room.geom_instance, self.width, self.height)
        return self._gl

    def _hires_renderer(self) -> GLRenderer:
        if self._gl_hires is None:
            scale = self.hires_scale
            self._gl_hires = GLRenderer(self.model, self._room.geom_instance, self.width * scale, self.height * scale)
        return self._gl_hires

    def _depth_and_segmentation(self) -> tuple[np.ndarray, np.ndarray]:
        """Depth and segmentation of the current state, computed once per state."""
        if self._view is None:
            self._sync()
            if self.seg_backend == "gl":
                _, depth, segmentation = self._renderer().render(self.data, self._pose, self.width, self.height, True)
            else:
                depth, segmentation = self._raycaster.render(self.data, self._pose, self.width, self.height)
            self._view = (depth, segmentation)
        return self._view

    def _visibility(self) -> tuple[np.ndarray, np.ndarray]:
        """Per instance: (in view within INTERACTION_DISTANCE on the floor plane, in view at all)."""
        depth, segmentation = self._depth_and_segmentation()
        n = len(self._instance_ids)
        in_view = np.bincount(segmentation.ravel(), minlength=n) > 0
        near = depth * self._floor_scale() <= INTERACTION_DISTANCE
        in_reach = np.bincount(segmentation[near], minlength=n) > 0
        in_view[0] = in_reach[0] = False
        return in_reach, in_view

    def _floor_scale(self) -> np.ndarray:
        """Per pixel: floor-plane distance of the hit point per metre of z-depth."""
        key = (self.width, self.height, self._pose.horizon)
        cached = self._floor_scale_cache
        if cached is None or cached[0] != key:
            _, forward, right, up = camera_basis(AgentPose(0.0, 0.0, 0, self._pose.horizon))
            a, b = pixel_rays(self.width, self.height)
            ray = forward + a[..., None] * right + b[..., None] * up
            cached = (key, np.hypot(ray[..., 0], ray[..., 1]))
            self._floor_scale_cache = cached
        return cached[1]


def box_distance(eye: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    """Distance from a point to a box (0 inside)."""
    return float(np.linalg.norm(np.maximum(np.maximum(lo - eye, 0.0), eye - hi)))
