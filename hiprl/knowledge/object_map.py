"""The top-down detected-object map the Meta-Controller's network reads.

One channel per class of the scene's vocabulary (IQUAD's small objects, then
its receptacles, in a kitchen; EQA's furniture and doorways in a house), over
the grid: a small object adds 1 at the cell of its box centre (so counts
survive a spatial sum), a receptacle marks the cells under its box footprint.
"""

from __future__ import annotations

from functools import cache

import numpy as np

from hiprl.knowledge.state import KnowledgeView
from hiprl.ontology import IQUAD_RECEPTACLE_CLASSES, SMALL_OBJECT_CLASSES
from hiprl.sim.types import GRID_SIZE

OBJECT_MAP_CLASSES: tuple[str, ...] = SMALL_OBJECT_CLASSES + IQUAD_RECEPTACLE_CLASSES


@cache
def _channels(classes: tuple[str, ...]) -> dict[str, int]:
    return {name: i for i, name in enumerate(classes)}


def object_map(view: KnowledgeView, classes: tuple[str, ...] = OBJECT_MAP_CLASSES) -> np.ndarray:
    """(len(classes), nx, nz) float32 over the knowledge state's grid; `classes` are the scene
    vocabulary's (`Vocabulary.classes`), IQUAD's by default."""
    channel = _channels(classes)
    frame = view.space.frame
    grid = np.zeros((len(classes),) + frame.shape, dtype=np.float32)
    objects = view.objects()
    if objects:
        centres = np.array([known.record.box.centre for known in objects])
        a, b, inside = frame.indices_of_points(centres[:, 0], centres[:, 2])
        channels = np.array([channel[known.object_class] for known in objects])
        np.add.at(grid, (channels[inside], a[inside], b[inside]), 1.0)
    for known in view.receptacles():
        box = known.record.box
        a0, b0 = frame.index((round(box.min[0] / GRID_SIZE), round(box.min[2] / GRID_SIZE)))
        a1, b1 = frame.index((round(box.max[0] / GRID_SIZE), round(box.max[2] / GRID_SIZE)))
        a0, b0 = max(a0, 0), max(b0, 0)
        a1, b1 = min(a1, frame.shape[0] - 1), min(b1, frame.shape[1] - 1)
        if a0 <= a1 and b0 <= b1:
            grid[channel[known.receptacle_class], a0:a1 + 1, b0:b1 + 1] = 1.0
    return grid
