"""Builds a HouseLayout as a MuJoCo model with dm_control's PyMJCF.

Frames and settings are the kitchens' (hiprl.sim.model: THOR (x, y, z) at MuJoCo (x, z, y),
no shadows, coarse tessellation, nothing collides). Each room has its own floor and walls in its
own colours: a wall between two rooms is two slabs, half WALL_THICKNESS each, one facing either
room, cut open at the doorways (with a lintel above DOOR_HEIGHT). One ceiling covers the house.
Each doorway is framed in dark wood (hiprl.sim.house_layout.door_frame_parts), standing out of
the wall into both rooms, so that the agent sees a doorway as a thing, not a mere hole.

Every large object is a body `h<i>` (i: its index in the layout's objects, from 1, which is also
its instance index for segmentation) built from SHAPES: parts given as fractions of the object's
box in its own frame (lateral, depth from the back to the front, height), so a part scales with
the object's drawn size and the layout's box bounds the whole object. A part is drawn in the
object's colour ("body"), a darker shade of it ("shade": seams, screens, cushions) or a fixed
accent (ACCENT_RGB: mattress, keys, handles, wheels, foliage), so the body colour is the one a
question about the object's colour means (MOUNTED_SHAPES: the same classes hung on a wall). Each door frame is a body `d<k>` (k: the doorway's
number in its id, "doorway|k"). The result is a hiprl.sim.model.RoomModel whose receptacle
instances are the layout's receptacles, in order (the objects, then the door frames), and which
has no mechanisms and no small-object pool.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from dm_control import mjcf

from hiprl.sim.appearance import RoomAppearance, Surface
from hiprl.sim.house_layout import (
    COLOUR_RGB,
    DOOR_FRAME_RGB,
    DOOR_HEIGHT,
    DOOR_WIDTH,
    WALL_THICKNESS,
    Doorway,
    HouseLayout,
    HouseObject,
    Room,
    door_frame_parts,
)
from hiprl.sim.model import (
    UNIFORM_APPEARANCE,
    WALL_HEIGHT,
    RoomModel,
    box_geom,
    surface_finishes,
    to_mj,
    visual_settings,
)

ACCENT_RGB: dict[str, tuple[float, float, float]] = {
    "light": (0.92, 0.92, 0.9), "dark": (0.07, 0.07, 0.08), "metal": (0.72, 0.73, 0.75),
    "leaf": (0.2, 0.5, 0.18), "glass": (0.72, 0.85, 0.92),
}
SHADE = 0.7  # a "shade" part is the body colour times this (plus SHADE_LIFT for dark bodies)
SHADE_LIFT = 0.15

Box = tuple[float, float, float, float, float, float]  # x0, y0, z0, x1, y1, z1 as fractions of the object's box


def _legs(x: float, y: float, top: float, finish: str = "body") -> tuple:
    """Four legs of width x and depth y at the corners, up to `top`."""
    return tuple(("box", (x0, y0, 0.0, x0 + x, y0 + y, top), finish)
                 for x0 in (0.02, 0.98 - x) for y0 in (0.02, 0.98 - y))


#: class -> parts (geom type, box fractions, finish). "cylinder" stands upright; "ycylinder" has its
#: axis front to back (dials, cones, doors), "xcylinder" side to side (wheels).
SHAPES: dict[str, tuple[tuple[str, Box, str], ...]] = {
    "sofa": (("box", (0, 0, 0, 1, 1, 0.45), "body"), ("box", (0, 0, 0.45, 1, 0.28, 1), "body"),
             ("box", (0, 0.28, 0.45, 0.09, 1, 0.7), "body"), ("box", (0.91, 0.28, 0.45, 1, 1, 0.7), "body"),
             ("box", (0.09, 0.28, 0.45, 0.91, 0.97, 0.53), "shade")),
    "ottoman": (("box", (0.02, 0.02, 0.15, 0.98, 0.98, 1), "body"),) + _legs(0.1, 0.1, 0.15, "dark"),
    "bed": (("box", (0, 0.04, 0, 1, 1, 0.3), "body"), ("box", (0, 0, 0, 1, 0.04, 1), "body"),
            ("box", (0.03, 0.05, 0.3, 0.97, 0.98, 0.5), "light"), ("box", (0.12, 0.07, 0.5, 0.88, 0.22, 0.58), "light"),
            ("box", (0.02, 0.38, 0.3, 0.98, 1, 0.54), "body")),
    "piano": (("box", (0, 0, 0, 1, 0.5, 1), "body"), ("box", (0, 0.5, 0.55, 1, 0.9, 0.62), "body"),
              ("box", (0.04, 0.5, 0.62, 0.96, 0.85, 0.65), "light"), ("box", (0.02, 0.8, 0, 0.07, 0.9, 0.55), "body"),
              ("box", (0.93, 0.8, 0, 0.98, 0.9, 0.55), "body")),
    "television": (("box", (0, 0.35, 0.38, 1, 0.6, 1), "body"), ("box", (0.04, 0.6, 0.43, 0.96, 0.62, 0.96), "shade"),
                   ("box", (0.45, 0.4, 0.1, 0.55, 0.52, 0.38), "body"), ("box", (0.25, 0.1, 0, 0.75, 0.9, 0.1), "body")),
    "tv_stand": (("box", (0, 0, 0, 1, 0.97, 1), "body"), ("box", (0.05, 0.97, 0.15, 0.95, 1, 0.85), "shade")),
    "refrigerator": (("box", (0, 0, 0, 1, 0.95, 1), "body"), ("box", (0, 0.95, 0.64, 1, 0.96, 0.66), "shade"),
                     ("box", (0.85, 0.95, 0.68, 0.9, 1, 0.92), "metal"), ("box", (0.85, 0.95, 0.35, 0.9, 1, 0.6), "metal")),
    "dishwasher": (("box", (0, 0, 0, 1, 0.96, 1), "body"), ("box", (0, 0.96, 0.86, 1, 0.98, 1), "shade"),
                   ("box", (0.2, 0.96, 0.76, 0.8, 1, 0.8), "metal")),
    "range_oven": (("box", (0, 0, 0, 1, 0.96, 0.96), "body"), ("box", (0.15, 0.96, 0.2, 0.85, 0.98, 0.62), "dark"),
                   ("box", (0.15, 0.96, 0.7, 0.85, 1, 0.74), "metal"))
                  + tuple(("cylinder", (x, y, 0.96, x + 0.3, y + 0.3, 1), "dark") for x in (0.1, 0.6) for y in (0.1, 0.55)),
    "table": (("box", (0, 0, 0.93, 1, 1, 1), "body"),) + _legs(0.06, 0.08, 0.93),
    "chair": (("box", (0, 0, 0.47, 1, 1, 0.53), "body"), ("box", (0, 0, 0.53, 1, 0.12, 1), "body")) + _legs(0.1, 0.1, 0.47),
    "sink": (("box", (0, 0.05, 0.78, 1, 1, 0.95), "body"), ("box", (0.1, 0.2, 0.94, 0.9, 0.9, 0.952), "shade"),
             ("box", (0.35, 0.3, 0, 0.65, 0.65, 0.78), "body"), ("box", (0.45, 0, 0.94, 0.55, 0.2, 1), "metal")),
    "toilet": (("cylinder", (0.1, 0.32, 0, 0.9, 1, 0.5), "body"), ("cylinder", (0.1, 0.32, 0.5, 0.9, 1, 0.54), "body"),
               ("box", (0.05, 0, 0.35, 0.95, 0.3, 1), "body")),
    "bathtub": (("box", (0, 0, 0, 1, 1, 0.12), "body"), ("box", (0, 0, 0.12, 1, 0.1, 1), "body"),
                ("box", (0, 0.9, 0.12, 1, 1, 1), "body"), ("box", (0, 0.1, 0.12, 0.05, 0.9, 1), "body"),
                ("box", (0.95, 0.1, 0.12, 1, 0.9, 1), "body")),
    "shower": (("box", (0, 0, 0, 1, 1, 0.05), "body"), ("box", (0, 0, 0.05, 1, 0.04, 1), "body"),
               ("box", (0, 0.04, 0.05, 0.03, 1, 1), "body"), ("box", (0.48, 0.04, 0.4, 0.52, 0.08, 0.95), "metal"),
               ("box", (0.4, 0.04, 0.92, 0.6, 0.3, 0.95), "metal")),
    "dresser": (("box", (0, 0, 0, 1, 0.97, 1), "body"), ("box", (0.02, 0.97, 0.32, 0.98, 1, 0.34), "shade"),
                ("box", (0.02, 0.97, 0.65, 0.98, 1, 0.67), "shade"))
               + tuple(("box", (0.44, 0.97, z, 0.56, 1, z + 0.04), "metal") for z in (0.15, 0.48, 0.8)),
    "desk": (("box", (0, 0, 0.94, 1, 1, 1), "body"), ("box", (0, 0.05, 0, 0.05, 0.95, 0.94), "body"),
             ("box", (0.95, 0.05, 0, 1, 0.95, 0.94), "body"), ("box", (0.05, 0.05, 0.45, 0.95, 0.1, 0.94), "body"),
             ("box", (0.65, 0.1, 0.55, 0.95, 0.95, 0.94), "body"), ("box", (0.67, 0.95, 0.74, 0.93, 0.96, 0.76), "shade")),
    "bookshelf": (("box", (0, 0, 0, 0.05, 1, 1), "body"), ("box", (0.95, 0, 0, 1, 1, 1), "body"),
                  ("box", (0.05, 0, 0, 0.95, 0.08, 1), "body"))
                 + tuple(("box", (0.05, 0.08, z, 0.95, 1, z + 0.03), "body") for z in (0.0, 0.32, 0.64, 0.97))
                 + tuple(("box", (x, 0.1, z + 0.03, x + 0.55, 0.85, z + 0.24), "shade")
                         for x, z in ((0.08, 0.0), (0.35, 0.32), (0.15, 0.64))),
    "wardrobe_cabinet": (("box", (0, 0, 0, 1, 0.97, 1), "body"), ("box", (0.49, 0.97, 0.02, 0.51, 1, 0.98), "shade"),
                         ("box", (0.42, 0.97, 0.45, 0.46, 1, 0.6), "metal"), ("box", (0.54, 0.97, 0.45, 0.58, 1, 0.6), "metal")),
    "washer": (("box", (0, 0, 0, 1, 0.96, 1), "body"), ("ycylinder", (0.2, 0.96, 0.2, 0.8, 1, 0.75), "dark"),
               ("box", (0, 0.96, 0.86, 1, 0.98, 1), "shade")),
    "fireplace": (("box", (0, 0, 0, 1, 0.9, 0.9), "body"), ("box", (0, 0, 0.9, 1, 1, 1), "shade"),
                  ("box", (0.25, 0.9, 0, 0.75, 0.91, 0.6), "dark")),
    "gym_equipment": (("box", (0.1, 0.15, 0, 0.9, 1, 0.12), "body"), ("box", (0.15, 0.18, 0.12, 0.85, 0.97, 0.13), "dark"),
                      ("box", (0.1, 0.1, 0.12, 0.16, 0.2, 0.8), "body"), ("box", (0.84, 0.1, 0.12, 0.9, 0.2, 0.8), "body"),
                      ("box", (0.1, 0, 0.8, 0.9, 0.25, 0.95), "body")),
    "car": (("box", (0, 0.02, 0.12, 1, 0.98, 0.55), "body"), ("box", (0.07, 0.25, 0.55, 0.93, 0.72, 1), "shade"))
           + tuple(("xcylinder", (x, y, 0, x + 0.08, y + 0.18, 0.3), "dark") for x in (0.0, 0.92) for y in (0.12, 0.7)),
    "plant": (("cylinder", (0.25, 0.25, 0, 0.75, 0.75, 0.35), "body"), ("ellipsoid", (0.05, 0.05, 0.3, 0.95, 0.95, 1), "leaf")),
    "loudspeaker": (("box", (0, 0, 0, 1, 0.94, 1), "body"), ("ycylinder", (0.15, 0.94, 0.5, 0.85, 1, 0.8), "dark"),
                    ("ycylinder", (0.25, 0.94, 0.2, 0.75, 1, 0.42), "dark")),
    "dressing_table": (("box", (0, 0, 0.46, 1, 1, 0.5), "body"), ("box", (0, 0, 0, 0.06, 1, 0.46), "body"),
                       ("box", (0.94, 0, 0, 1, 1, 0.46), "body"), ("box", (0.15, 0, 0.5, 0.85, 0.1, 1), "body"),
                       ("box", (0.2, 0.1, 0.55, 0.8, 0.12, 0.95), "glass")),
    "shoes_cabinet": (("box", (0, 0, 0, 1, 0.95, 1), "body"), ("box", (0.02, 0.95, 0.49, 0.98, 1, 0.51), "shade")),
    "towel_rack": (("box", (0, 0.3, 0, 0.08, 0.7, 1), "body"), ("box", (0.92, 0.3, 0, 1, 0.7, 1), "body"),
                   ("box", (0.08, 0.35, 0.82, 0.92, 0.65, 0.9), "body"), ("box", (0.08, 0.35, 0.5, 0.92, 0.65, 0.58), "body")),
    "water_dispenser": (("box", (0.1, 0.1, 0, 0.9, 0.9, 0.72), "body"), ("cylinder", (0.2, 0.2, 0.72, 0.8, 0.8, 1), "glass")),
}

#: class -> parts of one hung on a wall (HouseObject.mounted), where they differ from SHAPES: a
#: television is its screen alone, a plant stands on a small shelf.
MOUNTED_SHAPES: dict[str, tuple[tuple[str, Box, str], ...]] = {
    "television": (("box", (0, 0, 0, 1, 0.75, 1), "body"), ("box", (0.04, 0.75, 0.06, 0.96, 0.8, 0.94), "shade")),
    "plant": (("box", (0, 0, 0, 1, 1, 0.05), "dark"), ("cylinder", (0.25, 0.25, 0.05, 0.75, 0.75, 0.38), "body"),
              ("ellipsoid", (0.05, 0.05, 0.33, 0.95, 0.95, 1), "leaf")),
}


def build_house_model(layout: HouseLayout) -> RoomModel:
    root = mjcf.RootElement(model=layout.scene)
    root.compiler.angle = "radian"
    appearance = _appearance(layout)
    visual_settings(root, appearance.lighting)
    finishes = surface_finishes(root, appearance)
    root.default.geom.set_attributes(contype=0, conaffinity=0)
    world = root.worldbody
    x0, z0, x1, z1 = layout.bounds
    box_geom(world, (x0, WALL_HEIGHT, z0), (x1, WALL_HEIGHT + 0.1, z1), finishes["ceiling"])
    for k, room in enumerate(layout.rooms):
        rx0, rz0, rx1, rz1 = room.bounds
        box_geom(world, (rx0, -0.1, rz0), (rx1, 0.0, rz1), finishes[f"floor{k}"])
        doors = [d for d in layout.doorways if room.room_id in d.rooms]
        _walls(world, room, doors, finishes[f"wall{k}"])
    # in the order of layout.receptacles, whose instance indices they are
    bodies = [_object(world, f"h{index}", obj) for index, obj in enumerate(layout.objects, start=1)]
    bodies += [_door_frame(world, f"d{number}", door) for number, door in enumerate(layout.doorways, start=1)]
    model = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    instances = {spec.object_id: index for index, spec in enumerate(layout.receptacles, start=1)}
    body_instance = np.zeros(model.nbody, dtype=np.int32)
    for index, body in enumerate(bodies, start=1):
        body_instance[model.body(body.name).id] = index
    return RoomModel(model, instances, {}, {}, {}, body_instance[model.geom_bodyid], {})


def _appearance(layout: HouseLayout) -> RoomAppearance:
    surfaces = {"ceiling": Surface((0.95, 0.95, 0.93, 1.0))}
    for k, room in enumerate(layout.rooms):
        surfaces[f"floor{k}"] = Surface(room.floor_rgb + (1.0,))
        surfaces[f"wall{k}"] = Surface(room.wall_rgb + (1.0,))
    return RoomAppearance(surfaces, UNIFORM_APPEARANCE.lighting)


def _walls(world, room: Room, doors: list[Doorway], finish: dict) -> None:
    """The room's four wall slabs, inside its bounds, open at its doorways."""
    x0, z0, x1, z1 = room.bounds
    half = WALL_THICKNESS / 2
    # (fixed axis, fixed coordinate, inner edge, span along the wall); axis 0: a wall of constant x
    sides = ((0, x0, x0 + half, (z0, z1)), (0, x1, x1 - half, (z0, z1)),
             (2, z0, z0 + half, (x0, x1)), (2, z1, z1 - half, (x0, x1)))
    for axis, line, inner, (start, end) in sides:
        along = 2 if axis == 0 else 0
        openings = sorted(d.center[1 if axis == 0 else 0] for d in doors
                          if abs(d.center[0 if axis == 0 else 1] - line) < 1e-6)
        solid, lintels, cursor = [], [], start
        for centre in openings:
            solid.append((cursor, centre - DOOR_WIDTH / 2))
            lintels.append((centre - DOOR_WIDTH / 2, centre + DOOR_WIDTH / 2))
            cursor = centre + DOOR_WIDTH / 2
        solid.append((cursor, end))
        for pieces, bottom in ((solid, 0.0), (lintels, DOOR_HEIGHT)):
            for a, b in pieces:
                lo, hi = np.zeros(3), np.zeros(3)
                lo[axis], hi[axis] = sorted((line, inner))
                lo[along], hi[along] = a, b
                lo[1], hi[1] = bottom, WALL_HEIGHT
                box_geom(world, lo, hi, finish)


def _door_frame(world, body_name: str, doorway: Doorway):
    body = world.add("body", name=body_name)
    for lo, hi in door_frame_parts(doorway):
        box_geom(body, lo, hi, {"rgba": DOOR_FRAME_RGB + (1.0,)})
    return body


def _object(world, body_name: str, obj: HouseObject):
    sx, sy, sz = obj.size
    lateral, depth = (sz, sx) if obj.facing in (90, 270) else (sx, sz)
    extent = np.array([lateral, depth, sy])
    # local frame: +x lateral, +y towards the front, z up; THOR heading h is MuJoCo yaw -h
    body = world.add("body", name=body_name, pos=to_mj(obj.center), euler=(0, 0, -math.radians(obj.facing)))
    body_rgb = np.array(COLOUR_RGB[obj.colour])
    shade = body_rgb * SHADE + (SHADE_LIFT if body_rgb.mean() < 0.2 else 0.0)
    parts = MOUNTED_SHAPES.get(obj.object_type) if obj.mounted else None
    for kind, fractions, finish in parts or SHAPES[obj.object_type]:
        lo = (np.array(fractions[:3]) - 0.5) * extent
        hi = (np.array(fractions[3:]) - 0.5) * extent
        centre, half = (lo + hi) / 2, np.maximum((hi - lo) / 2, 1e-3)
        rgb = body_rgb if finish == "body" else shade if finish == "shade" else np.array(ACCENT_RGB[finish])
        rgba = tuple(float(c) for c in np.clip(rgb, 0, 1)) + (1.0,)
        if kind == "box":
            body.add("geom", type="box", pos=centre, size=half, rgba=rgba)
        elif kind == "cylinder":
            body.add("geom", type="cylinder", pos=centre, size=(min(half[0], half[1]), half[2]), rgba=rgba)
        elif kind == "ycylinder":
            body.add("geom", type="cylinder", pos=centre, size=(min(half[0], half[2]), half[1]),
                     euler=(math.pi / 2, 0, 0), rgba=rgba)
        elif kind == "xcylinder":
            body.add("geom", type="cylinder", pos=centre, size=(min(half[1], half[2]), half[0]),
                     euler=(0, math.pi / 2, 0), rgba=rgba)
        else:
            body.add("geom", type="ellipsoid", pos=centre, size=half, rgba=rgba)
    return body
