"""Show a room or a house: what the agent sees, and a top-down map.

    python -m hiprl.sim.show FloorPlan1 --seed 0 [--out DIR] [--size 256] [--openings 3]
    python -m hiprl.sim.show house-train-12 --seed 0 [--out DIR] [--size 256]

writes into DIR (default outputs/show/<room>-<seed>):
- start.png: RGB | depth | segmentation at the episode's start pose,
- open-<k>.png: the same at the opening poses of a few openable receptacles that hold
  something, before and after OpenObject,
- map.png: the room from above: reachable floor cells, receptacles (by class; upper
  cabinets hatched lighter), small objects (dots) and the agent (triangle).
For a house (hiprl.sim.house_layout), start.png and map.png: its rooms in their floor colours
and named, walls with their doorways (and their door frames' jambs), reachable cells, every
object in its colour and named (a dark edge on its front), and the agent.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from hiprl.sim.house_layout import (
    COLOUR_RGB,
    DOOR_FRAME_RGB,
    WALL_THICKNESS,
    HouseLayout,
    door_frame_parts,
    is_house_name,
    load_house,
)
from hiprl.sim.layout import DIRECTIONS, SCENES, RoomLayout, load_layout
from hiprl.sim.model import COLOURS, OBJECT_COLOURS
from hiprl.sim.types import GRID_SIZE, Action, AgentPose, Observation, SceneMetadata

MAP_SCALE = 120  # pixels a metre
HOUSE_MAP_SCALE = 48
PALETTE_SEED = 7


def _rgb(colour) -> tuple[int, int, int]:
    return tuple(int(255 * c) for c in colour[:3])


def top_down_map(layout: RoomLayout, metadata: SceneMetadata | None = None) -> Image.Image:
    """The room from above (x right, z up)."""
    x0, z0, x1, z1 = layout.bounds
    width, height = int((x1 - x0) * MAP_SCALE) + 20, int((z1 - z0) * MAP_SCALE) + 20

    def px(x: float, z: float) -> tuple[float, float]:
        return 10 + (x - x0) * MAP_SCALE, 10 + (z1 - z) * MAP_SCALE

    image = Image.new("RGB", (width, height), _rgb(COLOURS["wall"]))
    draw = ImageDraw.Draw(image)
    draw.rectangle([px(x0, z1), px(x1, z0)], fill=_rgb(COLOURS["floor"]))
    half = GRID_SIZE / 2 - 0.02
    for x, z in layout.floor:
        draw.rectangle([px(x - half, z + half), px(x + half, z - half)], fill=(205, 190, 160))
    for high in (False, True):  # floor-standing furniture first, wall cabinets over it
        for spec in layout.receptacles:
            if (spec.box_min[1] >= 1.4) != high:
                continue
            colour = _rgb(COLOURS.get(spec.object_type, COLOURS["Cabinet"]))
            if spec.object_type == "CounterTop":
                colour = (90, 90, 95)
            if high:
                colour = tuple(min(255, c + 60) for c in colour)
            a, b = px(spec.box_min[0], spec.box_max[2]), px(spec.box_max[0], spec.box_min[2])
            draw.rectangle([a, b], fill=colour if not high else None, outline=colour if high else (30, 30, 30),
                           width=3 if high else 1)
    if metadata is not None:
        for obj in metadata.objects:
            if obj.is_receptacle:
                continue
            cx, cz = px(obj.position[0], obj.position[2])
            draw.ellipse([cx - 4, cz - 4, cx + 4, cz + 4], fill=_rgb(OBJECT_COLOURS[obj.object_type]), outline=(0, 0, 0))
        _agent(draw, px, metadata.agent)
    return image


def house_map(layout: HouseLayout, metadata: SceneMetadata | None = None) -> Image.Image:
    """The house from above (x right, z up)."""
    x0, z0, x1, z1 = layout.bounds
    margin = 10

    def px(x: float, z: float) -> tuple[float, float]:
        return margin + (x - x0) * HOUSE_MAP_SCALE, margin + (z1 - z) * HOUSE_MAP_SCALE

    image = Image.new("RGB", (int((x1 - x0) * HOUSE_MAP_SCALE) + 2 * margin, int((z1 - z0) * HOUSE_MAP_SCALE) + 2 * margin),
                      (255, 255, 255))
    draw = ImageDraw.Draw(image)
    wall = max(2, round(WALL_THICKNESS * HOUSE_MAP_SCALE))
    for room in layout.rooms:
        rx0, rz0, rx1, rz1 = room.bounds
        draw.rectangle([px(rx0, rz1), px(rx1, rz0)], fill=_rgb(room.floor_rgb), outline=(40, 40, 40), width=wall)
    half = GRID_SIZE / 2
    for door in layout.doorways:  # the opening, in the floor's colour
        x, z = door.center
        room = layout.room(door.rooms[0])
        along = (0, 1) if door.heading in (90, 270) else (1, 0)
        a = px(x - along[0] * 0.5 - along[1] * half, z - along[1] * 0.5 - along[0] * half)
        b = px(x + along[0] * 0.5 + along[1] * half, z + along[1] * 0.5 + along[0] * half)
        draw.rectangle([min(a[0], b[0]), min(a[1], b[1]), max(a[0], b[0]), max(a[1], b[1])], fill=_rgb(room.floor_rgb))
        for lo, hi in door_frame_parts(door):
            if lo[1] == 0.0:  # a jamb; the lintel passes over the opening
                draw.rectangle([px(lo[0], hi[2]), px(hi[0], lo[2])], fill=_rgb(DOOR_FRAME_RGB))
    dot = 2
    for x, z in layout.floor:
        cx, cz = px(x, z)
        draw.rectangle([cx - dot, cz - dot, cx + dot, cz + dot], fill=(235, 230, 215))
    for obj in layout.objects:
        lo, hi = obj.box_min, obj.box_max
        draw.rectangle([px(lo[0], hi[2]), px(hi[0], lo[2])], fill=_rgb(COLOUR_RGB[obj.colour]), outline=(0, 0, 0))
        dx, dz = DIRECTIONS[obj.facing]  # the front edge
        front = [(lo[0], lo[2]), (hi[0], hi[2])]
        if dx:
            front = [((hi if dx > 0 else lo)[0], lo[2]), ((hi if dx > 0 else lo)[0], hi[2])]
        else:
            front = [(lo[0], (hi if dz > 0 else lo)[2]), (hi[0], (hi if dz > 0 else lo)[2])]
        draw.line([px(*front[0]), px(*front[1])], fill=(20, 20, 20), width=3)
        cx, cz = px(obj.center[0], obj.center[2])
        draw.text((cx, cz), obj.object_type.replace("_", " "), fill=(0, 0, 0), anchor="mm", stroke_width=2,
                  stroke_fill=(255, 255, 255))
    for room in layout.rooms:
        rx0, rz0, rx1, rz1 = room.bounds
        draw.text(px(rx0 + 0.15, rz1 - 0.15), room.room_id, fill=(20, 20, 120), anchor="la", stroke_width=2,
                  stroke_fill=(255, 255, 255))
    if metadata is not None:
        _agent(draw, px, metadata.agent)
    return image


def _agent(draw: ImageDraw.ImageDraw, px, pose: AgentPose) -> None:
    heading = np.radians(pose.rotation)
    forward = np.array([np.sin(heading), np.cos(heading)])
    side = np.array([forward[1], -forward[0]])
    centre = np.array([pose.x, pose.z])
    tip, left, right = centre + 0.18 * forward, centre - 0.1 * forward + 0.1 * side, centre - 0.1 * forward - 0.1 * side
    draw.polygon([px(*tip), px(*left), px(*right)], fill=(220, 30, 30), outline=(0, 0, 0))


def panel(observation: Observation) -> Image.Image:
    """RGB | depth | segmentation side by side."""
    parts = [observation.rgb]
    depth = observation.depth
    parts.append(np.repeat((255 * (1 - np.clip(depth / 5.0, 0, 1)))[..., None], 3, axis=2).astype(np.uint8))
    seg = observation.segmentation
    palette = np.random.default_rng(PALETTE_SEED).integers(40, 255, size=(len(observation.instance_ids), 3))
    palette[0] = 0
    parts.append(palette[seg].astype(np.uint8))
    return Image.fromarray(np.concatenate(parts, axis=1))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hiprl.sim.show", description=__doc__.split("\n")[0])
    parser.add_argument("scene", help=f"one of {SCENES[0]}..{SCENES[-1]}, or a house such as house-train-12")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--size", type=int, default=256, help="image width and height")
    parser.add_argument("--openings", type=int, default=3, help="how many receptacles to open")
    args = parser.parse_args(argv)
    if is_house_name(args.scene):
        return _show_house(parser, args)
    try:
        load_layout(args.scene)
    except ValueError as error:
        parser.exit(2, f"error: {error}\n")
    from hiprl.sim.kitchen import KitchenSimulator

    out = args.out or Path("outputs") / "show" / f"{args.scene}-{args.seed}"
    out.mkdir(parents=True, exist_ok=True)
    modalities = ("rgb", "depth", "segmentation")
    with KitchenSimulator(args.scene, args.size, args.size, modalities) as sim:
        observation = sim.reset(args.seed)
        panel(observation).save(out / "start.png")
        top_down_map(sim.layout, sim.metadata()).save(out / "map.png")
        metadata = sim.metadata()
        filled = [o for o in metadata.objects if o.is_receptacle and o.openable and o.contents]
        for k, receptacle in enumerate(filled[:args.openings]):
            spec = sim.layout.receptacle(receptacle.object_id)
            sim.teleport(spec.opening_pose)
            closed = sim.observe()
            result = sim.step(Action("OpenObject", spec.object_id))
            combined = Image.new("RGB", (3 * args.size, 2 * args.size))
            combined.paste(panel(closed), (0, 0))
            combined.paste(panel(result.observation), (0, args.size))
            combined.save(out / f"open-{k}.png")
            sim.step(Action("CloseObject", spec.object_id), ())
    print(f"wrote {out}")
    return 0


def _show_house(parser: argparse.ArgumentParser, args: argparse.Namespace) -> int:
    try:
        layout = load_house(args.scene)
    except ValueError as error:
        parser.exit(2, f"error: {error}\n")
    from hiprl.sim.house import HouseSimulator

    out = args.out or Path("outputs") / "show" / f"{args.scene}-{args.seed}"
    out.mkdir(parents=True, exist_ok=True)
    with HouseSimulator(layout, args.size, args.size, ("rgb", "depth", "segmentation")) as sim:
        panel(sim.reset(args.seed)).save(out / "start.png")
        house_map(layout, sim.metadata()).save(out / "map.png")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
