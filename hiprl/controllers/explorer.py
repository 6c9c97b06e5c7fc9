"""The Explorer: go where the most not-yet-seen cells come into view for the
fewest steps.

Candidates are the known-free cells and headings not visited yet. A
candidate's gain is the number of unseen cells inside its horizontal field of
view within `view_range` metres (occlusion ignored: it is an estimate); its
cost is the primitive steps to get there. It picks the highest
gain - distance_weight * steps and navigates there (looking down at `horizon`,
which shows floor and counter tops), then runs the detector.
"""

from __future__ import annotations

import math

import numpy as np

from hiprl.controllers.acting import Actor, BudgetExhausted, ControllerResult
from hiprl.controllers.navigator import Navigator
from hiprl.controllers.observer import Observer
from hiprl.controllers.search import AHEAD, HEADINGS, UNREACHABLE, shift_cells, step_distances
from hiprl.knowledge import FREE, KnowledgeView
from hiprl.sim.types import GRID_SIZE, HORIZONS, AgentPose


def view_offsets(heading: int, half_fov: float, view_range: float) -> list[tuple[int, int]]:
    """Cell offsets (da, db) inside the horizontal view wedge of a heading."""
    reach = int(view_range / GRID_SIZE)
    forward = np.array(AHEAD[heading], dtype=float)
    offsets = []
    for da in range(-reach, reach + 1):
        for db in range(-reach, reach + 1):
            length = math.hypot(da, db)
            if 0 < length <= reach and np.dot(forward, (da, db)) / length >= math.cos(half_fov):
                offsets.append((da, db))
    return offsets


class Explorer:
    def __init__(self, view: KnowledgeView, actor: Actor, navigator: Navigator, observer: Observer,
                 view_range: float = 3.0, distance_weight: float = 0.5, horizon: int = 30):
        if horizon not in HORIZONS:
            raise ValueError(f"horizon {horizon} is not one of {HORIZONS}")
        self.horizon = horizon
        self.view = view
        self.actor = actor
        self.navigator = navigator
        self.observer = observer
        self.distance_weight = distance_weight
        fx, _, cx, _ = navigator.intrinsics
        half_fov = math.atan2(cx, fx)
        self.offsets = [view_offsets(h, half_fov, view_range) for h in range(HEADINGS)]

    def choose(self) -> AgentPose | None:
        """The pose to explore next, None when nothing unseen is in reach."""
        space = self.view.space
        unseen = (~space.seen).astype(np.int32)
        gain = np.stack([sum(shift_cells(unseen, -da, -db) for da, db in self.offsets[h]) for h in range(HEADINGS)])
        steps = step_distances(self.navigator.traversable(), [self.navigator.state_of(self.actor.pose)])[0]
        candidate = (steps != UNREACHABLE) & (space.cells == FREE)[None] & (gain > 0)
        for pose in space.visited:
            if space.frame.contains(pose.cell):
                h = self.navigator.state_of(pose)[2]
                candidate[(h,) + space.frame.index(pose.cell)] = False
        if not candidate.any():
            return None
        score = np.where(candidate, gain - self.distance_weight * steps.astype(float), -np.inf)
        h, a, b = np.unravel_index(int(np.argmax(score)), score.shape)
        i, j = space.frame.cell((int(a), int(b)))
        return AgentPose(x=i * GRID_SIZE, z=j * GRID_SIZE, rotation=int(h) * 90, horizon=self.horizon)

    def run(self) -> ControllerResult:
        start = self.actor.steps
        try:
            with self.actor.timed("exploration planning"):
                target = self.choose()
            if target is None:
                return ControllerResult("nothing_to_explore", 0)
            result = self.navigator.go_to(target)
            self.observer.look()
        except BudgetExhausted as stop:
            return ControllerResult("budget_exhausted", self.actor.steps - start, str(stop))
        return ControllerResult("done" if result.arrived else "navigation_failed", self.actor.steps - start,
                                result.reason)
