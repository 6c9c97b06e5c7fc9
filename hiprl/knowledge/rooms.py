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
pose, or with its pose on a cell the map does not know as free, has no region.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from scipy.ndimage import label

from hiprl.knowledge.grid import FREE
from hiprl.knowledge.records import Box3D, KnownReceptacle
from hiprl.knowledge.state import SpaceView
from hiprl.sim.types import GRID_SIZE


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
        """The region of the cell the record is looked at from; 0 where that is unknown."""
        pose = known.record.interaction_pose
        if pose is None or not self.frame.contains(pose.cell):
            return 0
        return int(self.labels[self.frame.index(pose.cell)])
