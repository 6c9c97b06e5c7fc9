"""Cameras onto a kitchen model: RGB from MuJoCo's OpenGL renderer, depth and instance
segmentation from the same renderer or from ray casting (mj_multiRay).

The agent's camera is a pinhole with a 60 degree vertical field of view and square
pixels, at the agent's position, CAMERA_HEIGHT above the floor, pitched by the
horizon. Depth is z-depth (metres along the optical axis). Both sources of depth
and segmentation agree up to pixel edges; benchmarks/sim compares their speed.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from hiprl.sim.types import CAMERA_HEIGHT, FIELD_OF_VIEW, AgentPose

FAR = 20.0  # metres; rays that hit nothing report this depth


def intrinsics(width: int, height: int) -> tuple[float, float, float, float]:
    """(fx, fy, cx, cy) in pixels; pixel (u, v) centres sit at (u + 0.5, v + 0.5)."""
    fy = (height / 2) / math.tan(math.radians(FIELD_OF_VIEW) / 2)
    return fy, fy, width / 2, height / 2


def camera_basis(pose: AgentPose) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eye, forward, right and up of the camera, in MuJoCo coordinates (x, z_thor, y_thor)."""
    heading, pitch = math.radians(pose.rotation), math.radians(pose.horizon)
    forward = np.array([math.sin(heading) * math.cos(pitch), math.cos(heading) * math.cos(pitch), -math.sin(pitch)])
    right = np.array([math.cos(heading), -math.sin(heading), 0.0])
    up = np.cross(right, forward)
    eye = np.array([pose.x, pose.z, CAMERA_HEIGHT])
    return eye, forward, right, up


def pixel_rays(width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel offsets (a, b) such that a ray is forward + a * right + b * up (forward component 1)."""
    fx, fy, cx, cy = intrinsics(width, height)
    a = (np.arange(width) + 0.5 - cx) / fx
    b = -(np.arange(height) + 0.5 - cy) / fy
    return np.broadcast_to(a[None, :], (height, width)), np.broadcast_to(b[:, None], (height, width))


class RayCaster:
    """Depth and segmentation by casting one ray a pixel with mj_multiRay (no OpenGL)."""

    def __init__(self, model: mujoco.MjModel, geom_instance: np.ndarray):
        self.model = model
        self.geom_instance = np.append(geom_instance, 0).astype(np.int32)  # index -1: no hit
        self._rays: dict[tuple, np.ndarray] = {}

    def render(self, data: mujoco.MjData, pose: AgentPose, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
        eye, forward, right, up = camera_basis(pose)
        key = (width, height, pose.rotation, pose.horizon)
        vec = self._rays.get(key)
        if vec is None:
            a, b = pixel_rays(width, height)
            vec = (forward + a[..., None] * right + b[..., None] * up).reshape(-1, 3)
            norm = np.linalg.norm(vec, axis=1, keepdims=True)
            vec = np.ascontiguousarray(np.concatenate([vec / norm, norm], axis=1))
            self._rays[key] = vec
        n = width * height
        geom = np.empty(n, dtype=np.int32)
        dist = np.empty(n, dtype=np.float64)
        unit = np.ascontiguousarray(vec[:, :3]).ravel()
        mujoco.mj_multiRay(self.model, data, eye, unit, None, 1, -1, geom, dist, None, n, FAR)
        depth = np.where(geom >= 0, dist / vec[:, 3], FAR).astype(np.float32).reshape(height, width)
        segmentation = self.geom_instance[geom].reshape(height, width)
        return depth, segmentation


class GLRenderer:
    """MuJoCo's OpenGL renderer (MUJOCO_GL=egl for headless), one context per simulator.

    One segmentation pass yields depth too (both come from the same frame), so a step
    asking for depth and segmentation costs one frame, RGB a second one."""

    def __init__(self, model: mujoco.MjModel, geom_instance: np.ndarray, width: int, height: int):
        self.model = model
        self.geom_instance = geom_instance.astype(np.int32)
        # An offscreen buffer just the image's size: a software renderer pays per buffer pixel.
        model.vis.global_.offwidth, model.vis.global_.offheight = width, height
        self._gl = mujoco.GLContext(width, height)
        self._gl.make_current()
        self._context = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        self._scene = mujoco.MjvScene(model, maxgeom=model.ngeom + 10)
        self._option = mujoco.MjvOption()
        self._perturb = mujoco.MjvPerturb()
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._scene_instance: np.ndarray | None = None
        extent = model.stat.extent
        self._near, self._far = model.vis.map.znear * extent, model.vis.map.zfar * extent

    def render(self, data: mujoco.MjData, pose: AgentPose, width: int, height: int, segmentation: bool):
        """(rgb or None, depth, segmentation or None) of one frame."""
        self._gl.make_current()
        eye, forward, _, _ = camera_basis(pose)
        camera = self._camera
        camera.lookat[:] = eye + forward
        camera.distance = 1.0
        camera.azimuth = math.degrees(math.atan2(forward[1], forward[0]))
        camera.elevation = -pose.horizon
        mujoco.mjv_updateScene(self.model, data, self._option, self._perturb, camera,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = segmentation
        self._scene.flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = segmentation
        viewport = mujoco.MjrRect(0, 0, width, height)
        mujoco.mjr_render(viewport, self._scene, self._context)
        rgb = np.empty((height, width, 3), dtype=np.uint8)
        depth = np.empty((height, width), dtype=np.float32)
        mujoco.mjr_readPixels(rgb, depth, viewport, self._context)
        rgb, depth = rgb[::-1], depth[::-1]
        near, far = self._near, self._far
        depth = (near / (1 - depth * (1 - near / far))).astype(np.float32)
        if not segmentation:
            return np.ascontiguousarray(rgb), depth, None
        ids = rgb[..., 0].astype(np.int32) | (rgb[..., 1].astype(np.int32) << 8) | (rgb[..., 2].astype(np.int32) << 16)
        table = self._instances_of_scene()
        return None, depth, table[np.where(ids < len(table), ids, 0)]

    def _instances_of_scene(self) -> np.ndarray:
        """Scene geom index + 1 -> instance. The scene lists the model's geoms in model order
        every frame (nothing is switched off), so the table is built once."""
        scene = self._scene
        if self._scene_instance is None or len(self._scene_instance) != scene.ngeom + 1:
            table = np.zeros(scene.ngeom + 1, dtype=np.int32)
            for i in range(scene.ngeom):
                geom = scene.geoms[i]
                if geom.objtype == mujoco.mjtObj.mjOBJ_GEOM:
                    table[i + 1] = self.geom_instance[geom.objid]
            self._scene_instance = table
        return self._scene_instance

    def close(self) -> None:
        if self._gl is not None:
            # Freeing deletes GL objects by id in whichever context is current: make it this
            # one's, or another live simulator's textures and buffers go instead.
            self._gl.make_current()
            self._context.free()
            self._gl.free()
            self._gl = None
