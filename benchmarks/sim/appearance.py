"""Rooms as they look: a mosaic of several rooms' RGB frames, and the cost of rendering them.

    .venv/bin/python benchmarks/sim/appearance.py [--out benchmarks/sim/rooms.png] [--size 160]
    .venv/bin/python benchmarks/sim/appearance.py --timing 200   # ms per RGB frame, uniform vs varied

Each room is shown (top row) from the reachable pose that sees the most receptacles, cabinets
and a counter among them, while floor and wall each fill an eighth of the frame; the bottom
row shows the same pose with `appearance="uniform"`. --timing renders RGB frames
at 64 x 64 from the same poses, alternating between a uniform and a varied simulator of the
same room, and prints the mean milliseconds of each and their ratio.
"""

from __future__ import annotations

import argparse
import itertools
import time
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.sim.kitchen import KitchenSimulator
from hiprl.sim.render import camera_basis, pixel_rays
from hiprl.sim.types import CAMERA_HEIGHT, AgentPose

HERE = Path(__file__).resolve().parent
ROOMS = ("FloorPlan1", "FloorPlan3", "FloorPlan6", "FloorPlan12", "FloorPlan24", "FloorPlan30")
SURVEY_SIZE = 32  # segmentation resolution used to choose each room's pose
MIN_SHARE = 0.12  # of the frame, for floor and for wall


def showcase_pose(scene: str) -> AgentPose:
    """The pose that sees the most receptacles, cabinets and a counter among them, with floor and
    wall (background above the counters) each filling at least MIN_SHARE of the frame; horizon 0
    where one qualifies, else 30; ties: the first in floor order."""
    with KitchenSimulator(scene, SURVEY_SIZE, SURVEY_SIZE, ("depth", "segmentation"), appearance="uniform") as sim:
        sim.reset(0)
        kinds = {index: spec.object_type for index, spec in enumerate(sim.layout.receptacles, start=1)}
        for horizon in (0, 30):
            best, best_count = None, 0
            for (x, z), rotation in itertools.product(sim.layout.floor, (0, 90, 180, 270)):
                pose = AgentPose(float(x), float(z), rotation, horizon)
                sim.teleport(pose)
                observation = sim.observe()
                height = _hit_height(observation.depth, pose)
                background = observation.segmentation == 0
                floor, wall = (background & (height < 0.05)).mean(), (background & (height > 1.0)).mean()
                seen = {kinds[i] for i in np.unique(observation.segmentation) if i in kinds}
                count = len(np.unique(observation.segmentation)) - 1
                if (min(floor, wall) >= MIN_SHARE and {"Cabinet", "CounterTop"} <= seen and count > best_count):
                    best, best_count = pose, count
            if best is not None:
                return best
        raise ValueError(f"no pose of {scene} shows cabinets, a counter, floor and wall")


def _hit_height(depth: np.ndarray, pose: AgentPose) -> np.ndarray:
    """Height above the floor of the point each pixel sees."""
    _, forward, right, up = camera_basis(pose)
    a, b = pixel_rays(depth.shape[1], depth.shape[0])
    vertical = forward[2] + a * right[2] + b * up[2]  # MuJoCo z is up
    return CAMERA_HEIGHT + depth * vertical


def mosaic(scenes: tuple[str, ...], size: int) -> Image.Image:
    """Rooms side by side, named: varied on top, uniform below."""
    label = 14
    sheet = Image.new("RGB", (size * len(scenes), 2 * size + label), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for column, scene in enumerate(scenes):
        pose = showcase_pose(scene)
        for row, appearance in enumerate(("varied", "uniform")):
            with KitchenSimulator(scene, size, size, ("rgb",), appearance=appearance) as sim:
                sim.reset(0, pose)
                sheet.paste(Image.fromarray(sim.observe().rgb), (column * size, label + row * size))
        draw.text((column * size + 4, 1), scene, fill=(0, 0, 0))
    return sheet


def render_cost(scenes: tuple[str, ...], frames: int, size: int = 64) -> dict[str, float]:
    """Mean ms per RGB frame of a uniform and a varied simulator, timed alternately, same poses."""
    totals = {"uniform": 0.0, "varied": 0.0}
    count = 0
    for scene in scenes:
        sims = {appearance: KitchenSimulator(scene, size, size, ("rgb",), appearance=appearance)
                for appearance in totals}
        poses = [AgentPose(float(x), float(z), rotation, 0) for x, z in sims["uniform"].layout.floor
                 for rotation in (0, 90, 180, 270)][:: 7]
        for sim in sims.values():
            sim.reset(0)
            sim.observe()  # the first frame sets up the GL context
        for k in range(frames // len(scenes)):
            order = list(sims.items()) if k % 2 else list(sims.items())[::-1]  # neither always goes first
            for appearance, sim in order:
                sim.teleport(poses[k % len(poses)])
                start = time.perf_counter()
                sim.observe()
                totals[appearance] += time.perf_counter() - start
            count += 1
        for sim in sims.values():
            sim.close()
    means = {appearance: 1000 * total / count for appearance, total in totals.items()}
    means["ratio"] = means["varied"] / means["uniform"]
    return means


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, default=HERE / "rooms.png")
    parser.add_argument("--size", type=int, default=160, help="pixels a side of each frame")
    parser.add_argument("--rooms", nargs="+", default=list(ROOMS))
    parser.add_argument("--timing", type=int, default=0, metavar="FRAMES",
                        help="instead of the picture, time this many 64 x 64 RGB frames of each appearance")
    args = parser.parse_args()
    if args.timing:
        cost = render_cost(tuple(args.rooms), args.timing)
        print(f"uniform {cost['uniform']:.2f} ms, varied {cost['varied']:.2f} ms, ratio {cost['ratio']:.3f}")
        return
    mosaic(tuple(args.rooms), args.size).save(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
