"""The generated houses: generation time, and simulator steps per second against the kitchens'.

    .venv/bin/python benchmarks/sim/houses.py [--houses 100] [--steps 200] [--repeats 3]

- Generation: wall-clock seconds of `generate_house` for the first `houses` training houses
  (each generated once, uncached), by room count.
- Steps per second: steps_per_second.measure (the kitchens' benchmark: a fixed seeded walk of
  navigation actions, CPU time, llvmpipe on one thread) on the first training house of each room
  count from 2 to 8, at the default 64 x 64, rendering depth and segmentation (and RGB) every
  step, beside FloorPlan1 and FloorPlan30 measured in the same run and the kitchens' figures
  committed in results.md.
Writes houses.md and houses.png (a house from above and what the agent sees in it) beside this script.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

import numpy as np
import steps_per_second  # sets LP_NUM_THREADS and MUJOCO_GL before anything renders
from PIL import Image

from hiprl.sim.house import HouseSimulator
from hiprl.sim.house_layout import MAX_ROOMS, MIN_ROOMS, generate_house, viewing_poses
from hiprl.sim.kitchen import DEFAULT_WIDTH
from hiprl.sim.show import house_map

HERE = Path(__file__).resolve().parent
KITCHENS = ("FloorPlan1", "FloorPlan30")  # the fastest and the slowest kitchen of results.md
PICTURE_HOUSE = 14  # five rooms
VIEW_SIZE = 128


def generation(count: int) -> dict[int, list[float]]:
    """Seconds per house, by room count."""
    seconds: dict[int, list[float]] = {}
    for index in range(count):
        start = time.perf_counter()
        house = generate_house(index)
        seconds.setdefault(len(house.rooms), []).append(time.perf_counter() - start)
    return seconds


def house_rates(count: int, steps: int, repeats: int) -> list[dict]:
    rows = []
    for rooms in range(MIN_ROOMS, MAX_ROOMS + 1):
        house = next(h for h in map(generate_house, range(count)) if len(h.rooms) == rooms)
        for modalities in (steps_per_second.MODES["depth+seg"], steps_per_second.MODES["depth+seg+rgb"]):
            row = steps_per_second.measure(house.scene, DEFAULT_WIDTH, modalities, steps, repeats,
                                           simulator=HouseSimulator)
            row.update(rooms=rooms, objects=len(house.objects), geoms=_geoms(house))
            rows.append(row)
            print(f"{house.scene:16s} {rooms} rooms {'+'.join(modalities):24s} best {row['best_steps_per_s']:8.1f}",
                  flush=True)
    return rows


def _geoms(house) -> int:
    with HouseSimulator(house, 8, 8, ()) as sim:
        return int(sim.model.ngeom)


def kitchen_rates(steps: int, repeats: int) -> list[dict]:
    rows = []
    for scene in KITCHENS:
        for modalities in (steps_per_second.MODES["depth+seg"], steps_per_second.MODES["depth+seg+rgb"]):
            rows.append(steps_per_second.measure(scene, DEFAULT_WIDTH, modalities, steps, repeats))
            print(f"{scene:16s} {'+'.join(modalities):32s} best {rows[-1]['best_steps_per_s']:8.1f}", flush=True)
    return rows


def picture(path: Path) -> None:
    """The house from above, beside what the agent sees of four of its objects."""
    house = generate_house(PICTURE_HOUSE)
    with HouseSimulator(house, VIEW_SIZE, VIEW_SIZE, ("rgb",)) as sim:
        picked = house.objects[:: max(1, len(house.objects) // 4)][:4]
        views = []
        for obj in picked:  # each from the farthest pose that sees it, level or looking down
            poses = [p for p in viewing_poses(house, obj.object_id) if p.horizon in (0, 30)]
            pose = max(poses, key=lambda p: (np.hypot(p.x - obj.center[0], p.z - obj.center[2]), -p.horizon))
            sim.reset(0, pose, ())
            views.append(sim.observe(("rgb",)).rgb)
        top = house_map(house, sim.metadata())  # the agent where it saw the last one
    strip = np.concatenate([np.concatenate(views[:2], axis=1), np.concatenate(views[2:4], axis=1)], axis=0)
    canvas = Image.new("RGB", (top.width + strip.shape[1] + 10, max(top.height, strip.shape[0])), (255, 255, 255))
    canvas.paste(top, (0, 0))
    canvas.paste(Image.fromarray(strip), (top.width + 10, 0))
    canvas.save(path, optimize=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--houses", type=int, default=100)
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    seconds = generation(args.houses)
    houses = house_rates(args.houses, args.steps, args.repeats)
    kitchens = kitchen_rates(args.steps, args.repeats)
    picture(HERE / "houses.png")
    write_markdown(args, seconds, houses, kitchens, os.getloadavg()[0])


def write_markdown(args, seconds: dict[int, list[float]], houses: list[dict], kitchens: list[dict], load: float) -> None:
    every = [s for values in seconds.values() for s in values]
    # The benchmark itself keeps one core busy, so a load above 1.5 means another job ran beside it.
    machine = ("other jobs shared the cores, so wall-clock generation times are pessimistic" if load > 1.5
               else "otherwise idle")
    lines = ["# Houses: generation time and simulator steps per second", "",
             (f"Command: `.venv/bin/python benchmarks/sim/houses.py --houses {args.houses} --steps {args.steps} "
             f"--repeats {args.repeats}` ({os.cpu_count()} cores, 1-minute load average {load:.2f} at the end of the "
             f"run: {machine}; step rates are per core of CPU time, as in results.md)."), "",
             f"## Generation (the first {args.houses} training houses)", "",
             (f"Mean {statistics.mean(every) * 1000:.0f} ms, median {statistics.median(every) * 1000:.0f} ms, "
             f"slowest {max(every) * 1000:.0f} ms a house (the target is at most 1 s)."), "",
             "| rooms | houses | mean ms | slowest ms |", "|---|---|---|---|"]
    for rooms in sorted(seconds):
        values = seconds[rooms]
        lines.append(f"| {rooms} | {len(values)} | {statistics.mean(values) * 1000:.0f} | {max(values) * 1000:.0f} |")
    lines += ["", f"## Steps per second at {DEFAULT_WIDTH} x {DEFAULT_WIDTH}, best (median) of the repeats", "",
              "| scene | rooms | objects | geoms | depth+seg | depth+seg+rgb |", "|---|---|---|---|---|---|"]

    def cell(rows, scene, name):
        row = next(r for r in rows if r["scene"] == scene and r["modalities"] == list(steps_per_second.MODES[name]))
        return f"{row['best_steps_per_s']:,.0f} ({row['median_steps_per_s']:,.0f})"

    for row in houses[::2]:
        lines.append(f"| {row['scene']} | {row['rooms']} | {row['objects']} | {row['geoms']} | "
                     f"{cell(houses, row['scene'], 'depth+seg')} | {cell(houses, row['scene'], 'depth+seg+rgb')} |")
    for scene in KITCHENS:
        lines.append(f"| {scene} (this run) | 1 | | | {cell(kitchens, scene, 'depth+seg')} | "
                     f"{cell(kitchens, scene, 'depth+seg+rgb')} |")
    committed = json.loads((HERE / "results.json").read_text())["results"]
    committed = [r for r in committed if r["size"] == DEFAULT_WIDTH and r["seg_backend"] == "gl"]
    for scene in KITCHENS:
        lines.append(f"| {scene} (results.md) | 1 | | | {cell(committed, scene, 'depth+seg')} | "
                     f"{cell(committed, scene, 'depth+seg+rgb')} |")
    lines += ["", ("On a shared machine the rates move by up to a third between runs of the same command; compare "
              "the houses with the kitchens of the same run (\"this run\")."), "",
              "![a house from above and four views in it](houses.png)"]
    (HERE / "houses.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
