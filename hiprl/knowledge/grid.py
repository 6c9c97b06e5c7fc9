"""The room grid: which world cells the maps cover, and how cells map to array indices.

A cell is AI2-THOR's (i, j) = (round(x / GRID_SIZE), round(z / GRID_SIZE)),
the same as `AgentPose.cell`. Maps are arrays indexed [a, b] with
a = i - origin_i (along x) and b = j - origin_j (along z).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiprl.sim.types import GRID_SIZE

UNKNOWN, FREE, OCCUPIED = 0, 1, 2
CELL_STATES = {"unknown": UNKNOWN, "free": FREE, "occupied": OCCUPIED}


@dataclass(frozen=True)
class GridFrame:
    """The rectangle of cells a map covers."""

    origin: tuple[int, int]  # cell (i, j) at array index [0, 0]
    shape: tuple[int, int]  # (cells along x, cells along z)

    @classmethod
    def around(cls, floor_xz: np.ndarray, margin: int = 3) -> GridFrame:
        """The cells of a floor (N, 2 world x, z), plus `margin` cells on every side
        so that the furniture and walls around the floor have cells too."""
        floor_xz = np.asarray(floor_xz, dtype=float)
        if floor_xz.ndim != 2 or floor_xz.shape[1] != 2 or len(floor_xz) == 0:
            raise ValueError(f"floor must be a non-empty (N, 2) array of x, z; got shape {floor_xz.shape}")
        cells = np.rint(floor_xz / GRID_SIZE).astype(int)
        low = cells.min(axis=0) - margin
        high = cells.max(axis=0) + margin
        return cls(origin=(int(low[0]), int(low[1])), shape=(int(high[0] - low[0] + 1), int(high[1] - low[1] + 1)))

    def index(self, cell: tuple[int, int]) -> tuple[int, int]:
        return cell[0] - self.origin[0], cell[1] - self.origin[1]

    def cell(self, index: tuple[int, int]) -> tuple[int, int]:
        return index[0] + self.origin[0], index[1] + self.origin[1]

    def contains(self, cell: tuple[int, int]) -> bool:
        a, b = self.index(cell)
        return 0 <= a < self.shape[0] and 0 <= b < self.shape[1]

    def indices_of_points(self, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Array indices (a, b) of world points and a mask of those inside the frame."""
        a = np.rint(np.asarray(x) / GRID_SIZE).astype(int) - self.origin[0]
        b = np.rint(np.asarray(z) / GRID_SIZE).astype(int) - self.origin[1]
        inside = (a >= 0) & (a < self.shape[0]) & (b >= 0) & (b < self.shape[1])
        return a, b, inside

    def cell_centres(self) -> tuple[np.ndarray, np.ndarray]:
        """World x and z of every cell centre, each shaped like the map."""
        a, b = np.meshgrid(np.arange(self.shape[0]), np.arange(self.shape[1]), indexing="ij")
        return (a + self.origin[0]) * GRID_SIZE, (b + self.origin[1]) * GRID_SIZE

    def grid_of_cells(self, floor_xz: np.ndarray) -> np.ndarray:
        """The map (FREE where the floor has a cell, OCCUPIED elsewhere): the true
        grid that `navigation=gt` is given."""
        grid = np.full(self.shape, OCCUPIED, dtype=np.int8)
        floor_xz = np.asarray(floor_xz, dtype=float)
        a, b, inside = self.indices_of_points(floor_xz[:, 0], floor_xz[:, 1])
        grid[a[inside], b[inside]] = FREE
        return grid
