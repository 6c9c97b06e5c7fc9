"""Camera geometry: pixels with depth to world points, for the agent's pinhole camera.

The camera sits at (x, CAMERA_HEIGHT, z) of the agent pose, heading
`rotation` (0 faces +z, 90 faces +x), pitched down by `horizon` degrees.
Image rows grow downwards and columns to the right; a pixel's centre is at
(column + 0.5, row + 0.5); depth is z-depth along the optical axis.
"""

from __future__ import annotations

import math

import numpy as np

from hiprl.sim.types import CAMERA_HEIGHT, AgentPose

Intrinsics = tuple[float, float, float, float]  # fx, fy, cx, cy in pixels


def camera_axes(pose: AgentPose) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Camera position and its right, up and forward unit vectors in the world frame."""
    yaw, pitch = math.radians(pose.rotation), math.radians(pose.horizon)
    forward = np.array([math.sin(yaw) * math.cos(pitch), -math.sin(pitch), math.cos(yaw) * math.cos(pitch)])
    right = np.array([math.cos(yaw), 0.0, -math.sin(yaw)])
    up = np.array([math.sin(yaw) * math.sin(pitch), math.cos(pitch), math.cos(yaw) * math.sin(pitch)])
    return np.array([pose.x, CAMERA_HEIGHT, pose.z]), right, up, forward


def backproject(rows: np.ndarray, cols: np.ndarray, depth: np.ndarray, pose: AgentPose,
                intrinsics: Intrinsics) -> np.ndarray:
    """World points (N, 3) of pixels (rows, cols) at z-depths `depth` (metres)."""
    fx, fy, cx, cy = intrinsics
    depth = np.asarray(depth, dtype=float)
    x_cam = (np.asarray(cols) + 0.5 - cx) / fx * depth
    y_cam = -(np.asarray(rows) + 0.5 - cy) / fy * depth
    origin, right, up, forward = camera_axes(pose)
    return origin + np.outer(x_cam, right) + np.outer(y_cam, up) + np.outer(depth, forward)


def project(points: np.ndarray, pose: AgentPose, intrinsics: Intrinsics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Inverse of `backproject`: (rows, cols, z-depth) of world points (float pixel coordinates)."""
    fx, fy, cx, cy = intrinsics
    origin, right, up, forward = camera_axes(pose)
    rel = np.asarray(points, dtype=float) - origin
    depth = rel @ forward
    cols = rel @ right / depth * fx + cx - 0.5
    rows = -(rel @ up) / depth * fy + cy - 0.5
    return rows, cols, depth
