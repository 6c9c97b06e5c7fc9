"""Depth and instance masks of hand-made scenes (boxes on a floor at y = 0), by ray casting."""

from __future__ import annotations

import numpy as np

from hiprl.perception.geometry import camera_axes
from hiprl.sim.types import Observation


def intrinsics(size: int) -> tuple[float, float, float, float]:
    """A square image with a 60-degree field of view."""
    focal = size / 2 / np.tan(np.radians(30))
    return focal, focal, size / 2, size / 2


INTRINSICS = intrinsics(64)


def render(boxes: dict[str, tuple[tuple, tuple]], pose, size: int = 64) -> Observation:
    """Observation with z-depth and segmentation of `boxes` (id -> (min, max)) seen from `pose`."""
    fx, fy, cx, cy = intrinsics(size)
    rows, cols = np.mgrid[0:size, 0:size]
    origin, right, up, forward = camera_axes(pose)
    # Ray directions scaled so that the ray parameter is the z-depth.
    dirs = (((cols + 0.5 - cx) / fx)[..., None] * right + (-(rows + 0.5 - cy) / fy)[..., None] * up + forward)
    dirs = dirs.reshape(-1, 3)
    depth = np.full(len(dirs), np.inf)
    label = np.zeros(len(dirs), dtype=np.int32)
    with np.errstate(divide="ignore", invalid="ignore"):
        floor_t = np.where(dirs[:, 1] < 0, -origin[1] / dirs[:, 1], np.inf)
        depth = np.minimum(depth, floor_t)
        ids = ("",) + tuple(boxes)
        for index, (low, high) in enumerate(boxes.values(), start=1):
            t0 = (np.asarray(low) - origin) / dirs
            t1 = (np.asarray(high) - origin) / dirs
            near = np.nanmax(np.minimum(t0, t1), axis=1)
            far = np.nanmin(np.maximum(t0, t1), axis=1)
            hit = (near <= far) & (near > 0) & (near < depth)
            depth[hit] = near[hit]
            label[hit] = index
    return Observation(pose=pose, depth=depth.reshape(size, size).astype(np.float32),
                       segmentation=label.reshape(size, size), instance_ids=ids)
