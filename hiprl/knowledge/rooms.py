"""Rooms as regions of the free-space map: observed free cells that connect without passing a doorway.

A house's rooms meet only at doorways, so once the cells in every known
doorway's opening are cut out of the free cells, each connected piece of what
is left lies in one room (a room the agent has seen in parts can be several
pieces). Only free cells the agent has observed (seen, or stood on) count: a
doorway is recognised when it is seen, so two rooms join only through floor
seen through a doorway that was seen too. A map given whole (`navigation=gt`)
would otherwise join the rooms of every doorway not yet recognised. A piece of
furniture stands in the region of the cell it is looked at or reached from
(its record's `interaction_pose`): that cell is on the furniture's own side of
any wall, where its nearest free cells may be across one. Furniture with no such
pose (a learned detector knows no layout, so it gives none) stands in the region
of the last region cell on the line of sight to its box from where the agent
stood when it became a record (`seen_from`): walls block sight, so that cell is
in the furniture's room even when it was seen through a doorway from another.
Furniture with neither, or whose cell is in no region, has none.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from scipy.ndimage import label

from hiprl.knowledge.grid import FREE
from hiprl.knowledge.records import Box3D, KnownReceptacle
from hiprl.knowledge.state import SpaceView
from hiprl.sim.types import GRID_SIZE, AgentPose


def _doorway_cells(xs: np.ndarray, zs: np.ndarray, box: Box3D) -> np.ndarray:
    """Of cells centred at (xs, zs), those whose centres lie within half a cell of a doorway box's
    footprint (the cells in its opening)."""
    margin = GRID_SIZE / 2
    return ((xs >= box.min[0] - margin) & (xs <= box.max[0] + margin)
            & (zs >= box.min[2] - margin) & (zs <= box.max[2] + margin))


class RoomRegions:
    """The map's room regions (`labels`: (nx, nz) int, 0 where a cell is in none), from the
    observed free cells of `space` with the openings of `doorways` cut out."""

    def __init__(self, space: SpaceView, doorways: Iterable[KnownReceptacle]):
        observed = space.seen.copy()
        for pose in space.visited:
            if space.frame.contains(pose.cell):
                observed[space.frame.index(pose.cell)] = True
        passable = (space.cells == FREE) & observed
        xs, zs = space.frame.cell_centres()
        for doorway in doorways:
            passable &= ~_doorway_cells(xs, zs, doorway.record.box)
        self.frame = space.frame
        self.labels, self.count = label(passable)  # 4-connected: a diagonal step crosses no wall corner

    def region_of(self, known: KnownReceptacle) -> int:
        """The region the record stands in (the module's docstring says how); 0 where unknown."""
        record = known.record
        if record.interaction_pose is not None:
            cell = record.interaction_pose.cell
            return int(self.labels[self.frame.index(cell)]) if self.frame.contains(cell) else 0
        if record.seen_from is not None:
            return self._region_before(record.seen_from, record.box)
        return 0

    def _region_before(self, viewer: AgentPose, box: Box3D) -> int:
        """The last region on the floor line from the viewer to the box's centre before it
        enters the box's footprint."""
        start = np.array([viewer.x, viewer.z])
        end = np.array([(box.min[0] + box.max[0]) / 2, (box.min[2] + box.max[2]) / 2])
        samples = max(int(np.ceil(np.linalg.norm(end - start) / (GRID_SIZE / 4))), 1) + 1
        points = start + np.linspace(0.0, 1.0, samples)[:, None] * (end - start)
        in_box = ((points[:, 0] >= box.min[0]) & (points[:, 0] <= box.max[0])
                  & (points[:, 1] >= box.min[2]) & (points[:, 1] <= box.max[2]))
        before = points[:np.argmax(in_box)] if in_box.any() else points
        a, b, inside = self.frame.indices_of_points(before[:, 0], before[:, 1])
        regions = self.labels[a[inside], b[inside]]
        regions = regions[regions > 0]
        return int(regions[-1]) if len(regions) else 0
