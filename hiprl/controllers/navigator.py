"""The Navigator: A* on the free-space map to a pose, and the map itself.

`navigation=gt` is handed the true grid of reachable cells. `navigation=mapped`
starts knowing nothing, treats unknown cells as passable (the only way to get
anywhere), builds the map from depth as it moves, and replans when a
MoveAhead is blocked (the cell ahead becomes occupied) or when the map shows
its path crossing an obstacle.

Depth is the agent's own (`DepthEstimator`): the depth camera's with GT
perception, the learned detector's prediction from RGB with learned
perception. It is asked for at a navigation step only while the path ahead
crosses cells not yet mapped (rendering it costs more than the step itself);
the detector's views are mapped too.

Mapping from depth: pixels are backprojected to the world; points near floor
height make their cell free, points between `obstacle_min_height` and
`obstacle_max_height` (enough of them in one view) make it occupied; cells the
agent has stood on stay free. Every cell a depth point falls in counts as
seen, which the Explorer uses.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import label

from hiprl.controllers.acting import Actor
from hiprl.controllers.search import AHEAD, UNREACHABLE, State, astar, heading_of, step_distances
from hiprl.knowledge import FREE, OCCUPIED, UNKNOWN, KnowledgeView, SpaceWriter
from hiprl.perception.detector import DepthEstimator, SensorDepth
from hiprl.perception.geometry import Intrinsics, backproject
from hiprl.sim.types import CAMERA_HEIGHT, HORIZONS, AgentPose, Observation

NAVIGATION_MODES = ("gt", "mapped")
SURFACE_NUDGE = 0.03  # metres
HORIZON_STEP = 30


@dataclass
class NavigationConfig:
    """How the Navigator knows free space (`mode`) and how it maps it from depth."""

    mode: str = "mapped"
    floor_max_height: float = 0.05  # metres: depth points below this are floor
    obstacle_min_height: float = 0.15
    obstacle_max_height: float = 1.3  # above it, furniture hangs over the floor (upper cabinets)
    min_obstacle_points: int = 2  # per cell and view, before the cell is occupied
    depth_stride: int = 2  # map every n-th pixel row and column
    max_range: float = 5.0  # metres: depth further away is not mapped
    max_replans: int = 40

    def __post_init__(self):
        if self.mode not in NAVIGATION_MODES:
            raise ValueError(f"navigation mode must be one of {', '.join(NAVIGATION_MODES)}, got {self.mode!r}")
        if self.depth_stride < 1:
            raise ValueError(f"depth_stride must be at least 1, got {self.depth_stride}")
        if not self.floor_max_height < self.obstacle_min_height < self.obstacle_max_height:
            raise ValueError("need floor_max_height < obstacle_min_height < obstacle_max_height")

    @property
    def mapped(self) -> bool:
        return self.mode == "mapped"


@dataclass(frozen=True)
class NavigationResult:
    arrived: bool
    steps: int
    reason: str = ""


def _horizon_steps(a: int, b: int) -> int:
    return abs(a - b) // HORIZON_STEP


class Navigator:
    """Owns the space section: the map, coverage and visited poses, mapped from `depth`'s images."""

    def __init__(self, view: KnowledgeView, writer: SpaceWriter, actor: Actor, config: NavigationConfig,
                 intrinsics: Intrinsics, true_grid: np.ndarray | None = None, depth: DepthEstimator | None = None):
        self.view = view
        self.writer = writer
        self.actor = actor
        self.config = config
        self.intrinsics = intrinsics
        self.depth = depth if depth is not None else SensorDepth()
        if not config.mapped:
            if true_grid is None:
                raise ValueError("navigation=gt needs the true grid")
            writer.set_cells(true_grid)
        self._fields: dict[State, np.ndarray] = {}
        self._fields_revision = -1
        self._blocked: set[tuple[int, int]] = set()  # cells a MoveAhead into was refused

    @property
    def frame(self):
        return self.view.space.frame

    def reveal(self) -> None:
        """Count every cell as seen: for an agent given the whole house from the start (the
        planner with global information), whose knowledge is not what its camera showed."""
        self.writer.mark_seen(np.ones(self.frame.shape, dtype=bool))

    def state_of(self, pose: AgentPose) -> State:
        a, b = self.frame.index(pose.cell)
        return a, b, heading_of(pose.rotation)

    def traversable(self) -> np.ndarray:
        cells = self.view.space.cells
        return cells == FREE if not self.config.mapped else cells != OCCUPIED

    def reachable_from(self, pose: AgentPose) -> np.ndarray:
        """The cells a walk from `pose` can reach on the map (MoveAhead moves along the grid's
        axes, so 4-connected traversable cells)."""
        traversable = self.traversable()
        if not self.frame.contains(pose.cell):
            return np.zeros_like(traversable)
        a, b = self.frame.index(pose.cell)
        traversable[a, b] = True
        labels, _ = label(traversable)
        return labels == labels[a, b]

    def _traversable_to(self, pose: AgentPose) -> np.ndarray:
        traversable = self.traversable()
        a, b, _ = self.state_of(pose)
        if self.config.mapped and (a, b) not in self._blocked:
            # Depth may wrongly fill the goal's cell; only a refused step proves it blocked.
            traversable[a, b] = True
        return traversable

    # --- perception of free space -------------------------------------------------

    def observe(self, observation: Observation) -> None:
        """Update the map (mapped mode) and coverage from the depth of an observation's view."""
        pose = observation.pose
        if self.frame.contains(pose.cell):
            a, b = self.frame.index(pose.cell)
            self.writer.mark(np.array([a]), np.array([b]), FREE)
        depth = self.depth.depth(observation, self.intrinsics)
        if depth is None:
            return
        stride = self.config.depth_stride
        depth = depth[::stride, ::stride]
        rows, cols = np.nonzero(np.isfinite(depth) & (depth > 0) & (depth <= self.config.max_range))
        points = backproject(rows * stride, cols * stride, depth[rows, cols], pose, self.intrinsics)
        # A surface seen belongs to the cell behind it: nudge points away from the camera, so
        # that a wall standing on a cell boundary falls in the cell beyond the floor.
        away = points[:, [0, 2]] - (pose.x, pose.z)
        away *= SURFACE_NUDGE / np.maximum(np.linalg.norm(away, axis=1, keepdims=True), 1e-6)
        a, b, inside = self.frame.indices_of_points(points[:, 0] + away[:, 0], points[:, 2] + away[:, 1])
        a, b, height = a[inside], b[inside], points[inside, 1]
        seen = np.zeros(self.frame.shape, dtype=bool)
        seen[a, b] = True
        self.writer.mark_seen(seen)
        if not self.config.mapped:
            return
        # A depth error e moves a point along its ray, and so its height by about e times its
        # drop below the camera: a floor point seen 10% short sits 0.15 m up. Widen both height
        # tests by that much, so that an estimated depth's error maps neither floor as obstacle
        # nor, as often, obstacle as floor (points in between mark nothing).
        slack = self.depth.depth_relative_error * np.abs(CAMERA_HEIGHT - height)
        obstacle = (height - slack > self.config.obstacle_min_height) & (height < self.config.obstacle_max_height)
        counts = np.zeros(self.frame.shape, dtype=np.int32)
        np.add.at(counts, (a[obstacle], b[obstacle]), 1)
        occupied = counts >= self.config.min_obstacle_points
        floor = np.zeros(self.frame.shape, dtype=bool)
        floor_points = height < self.config.floor_max_height + slack
        floor[a[floor_points], b[floor_points]] = True
        for visited in self.view.space.visited:
            if self.frame.contains(visited.cell):
                occupied[self.frame.index(visited.cell)] = False
        self.writer.mark(*np.nonzero(floor & ~occupied), FREE)
        self.writer.mark(*np.nonzero(occupied), OCCUPIED)

    # --- going places --------------------------------------------------------------

    def path_to(self, pose: AgentPose) -> list[str] | None:
        """Primitive actions from the current pose to `pose`, None when the map has no way."""
        goal = self.state_of(pose)
        if not self.frame.contains(pose.cell):
            return None
        path = astar(self._traversable_to(pose), self.state_of(self.actor.pose), goal)
        if path is None:
            return None
        horizon = self.actor.pose.horizon
        look = "LookDown" if pose.horizon > horizon else "LookUp"
        return path + [look] * _horizon_steps(horizon, pose.horizon)

    def go_to(self, pose: AgentPose) -> NavigationResult:
        """Walk to `pose` (cell, heading, horizon), replanning when blocked.

        Raises BudgetExhausted (from the Actor) when the episode's steps run out."""
        if pose.horizon not in HORIZONS:
            raise ValueError(f"horizon {pose.horizon} is not one of {HORIZONS}")
        start_steps = self.actor.steps
        try:
            result = self._walk_to(pose)
        finally:
            self.writer.record_visit(self.actor.pose)
        return NavigationResult(result[0], self.actor.steps - start_steps, result[1])

    def _walk_to(self, pose: AgentPose) -> tuple[bool, str]:
        """(arrived, why not) after walking towards `pose`, replanning on the way."""
        for _ in range(self.config.max_replans):
            with self.actor.timed("navigation planning"):
                path = self.path_to(pose)
            if path is None:
                return False, "no path on the map"
            if not path:
                break
            replan = False
            for index, action in enumerate(path):
                before = self.actor.pose
                # Depth is costly to render: ask for it only while the way ahead is not yet mapped.
                looking = self.config.mapped and self._crosses_unknown(path[index:])
                result = self.actor.step(action, modalities=self.depth.depth_modalities if looking else ())
                if not result.success:
                    if action != "MoveAhead":
                        return False, result.error
                    self._mark_blocked(before)
                    replan = True
                    break
                if looking:
                    self.observe(result.observation)
                    if not self._still_passable(path[index + 1:], pose):
                        replan = True
                        break
            if not replan:
                break
        else:
            return False, "too many replans"
        here = self.actor.pose
        arrived = (here.cell, heading_of(here.rotation), here.horizon) == (
            pose.cell, heading_of(pose.rotation), pose.horizon)
        return arrived, "" if arrived else "stopped short"

    def _mark_blocked(self, pose: AgentPose) -> None:
        a, b, h = self.state_of(pose)
        da, db = AHEAD[h]
        if 0 <= a + da < self.frame.shape[0] and 0 <= b + db < self.frame.shape[1]:
            self._blocked.add((a + da, b + db))
            self.writer.mark(np.array([a + da]), np.array([b + db]), OCCUPIED)

    def _cells_ahead(self, remaining: list[str]) -> list[tuple[int, int]]:
        """The cells the remaining actions walk into, from the current pose."""
        a, b, h = self.state_of(self.actor.pose)
        cells = []
        for action in remaining:
            if action == "MoveAhead":
                a, b = a + AHEAD[h][0], b + AHEAD[h][1]
                cells.append((a, b))
            elif action in ("RotateLeft", "RotateRight"):
                h = (h + (1 if action == "RotateRight" else -1)) % len(AHEAD)
        return cells

    def _still_passable(self, remaining: list[str], goal: AgentPose) -> bool:
        traversable = self._traversable_to(goal)
        return all(traversable[cell] for cell in self._cells_ahead(remaining))

    def _crosses_unknown(self, remaining: list[str]) -> bool:
        cells = self.view.space.cells
        return any(cells[cell] == UNKNOWN for cell in self._cells_ahead(remaining))

    # --- distances for planning ------------------------------------------------------

    def distances(self, poses: list[AgentPose]) -> np.ndarray:
        """(n, n) primitive-step path lengths between poses on the current map
        (turns, moves and horizon changes); UNREACHABLE where no path exists.

        Each pose's distance field is kept until the map changes, so replanning
        with the same locations on an unchanged map costs table lookups only."""
        if self._fields_revision != self.view.space.revision:
            self._fields, self._fields_revision = {}, self.view.space.revision
        states = [self.state_of(p) for p in poses]
        missing = sorted({s for s in states if s not in self._fields})
        if missing:
            with self.actor.timed("distance tables"):
                fields = step_distances(self.traversable(), missing)
            self._fields.update(zip(missing, fields))
        table = np.empty((len(poses), len(poses)), dtype=np.int64)
        for i, (source, pose_i) in enumerate(zip(states, poses)):
            field = self._fields[source]
            for j, (target, pose_j) in enumerate(zip(states, poses)):
                steps = int(field[target[2], target[0], target[1]])
                table[i, j] = UNREACHABLE if steps == UNREACHABLE else steps + _horizon_steps(
                    pose_i.horizon, pose_j.horizon)
        return table
