"""Primitive steps per second of the kitchen simulator, one CPU core.

    .venv/bin/python benchmarks/sim/steps_per_second.py [--steps 200] [--repeats 3]

Each measurement walks a fixed seeded sequence of navigation actions (MoveAhead,
turns, LookUp/LookDown) and renders, every step, what the mode asks for:
- none: modalities=() (a plain step, the Planner/Navigator's common case),
- depth+seg: ground-truth depth and instance segmentation (one OpenGL frame),
- depth+seg+rgb: the same and the RGB image (a second frame),
- depth+seg raycast: depth and segmentation by mj_multiRay instead of OpenGL.
Software OpenGL (Mesa llvmpipe through EGL) is held to one thread
(LP_NUM_THREADS=1), and rates are steps per second of the process's CPU time
(all its threads), so they are per core and hold on a shared, busy machine; the
wall-clock median is recorded too. Reports the best and the median of `repeats`
runs; writes results.json and results.md beside this script.
"""

from __future__ import annotations

import os

os.environ.setdefault("LP_NUM_THREADS", "1")  # llvmpipe: one rendering thread, per-core numbers
os.environ.setdefault("MUJOCO_GL", "egl")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from hiprl.sim.kitchen import DEFAULT_WIDTH, KitchenSimulator  # noqa: E402
from hiprl.sim.types import NAVIGATION_ACTIONS, Action  # noqa: E402

ROOMS = ("FloorPlan1", "FloorPlan15", "FloorPlan30")  # 29, 22 and 52 receptacles
RESOLUTIONS = (32, 64, 96, 128, 192, 256, 300)
MODES = {"none": (), "depth+seg": ("depth", "segmentation"), "depth+seg+rgb": ("rgb", "depth", "segmentation")}
HERE = Path(__file__).resolve().parent


def measure(scene: str, size: int, modalities: tuple[str, ...], steps: int, repeats: int,
            seg_backend: str = "gl", simulator: type = KitchenSimulator) -> dict:
    """Steps per second of a fixed seeded walk in `scene`, built by `simulator` (a class taking the
    kitchen simulator's arguments: KitchenSimulator or HouseSimulator)."""
    with simulator(scene, size, size, modalities, seg_backend=seg_backend) as sim:
        sim.reset(0)
        rng = np.random.default_rng(0)
        actions = [Action(NAVIGATION_ACTIONS[i]) for i in rng.integers(len(NAVIGATION_ACTIONS), size=steps)]
        for action in actions[:10]:  # warm up: GL context, caches
            sim.step(action)
        cpu_rates, wall_rates = [], []
        for _ in range(repeats):
            sim.reset(0)
            cpu, wall = time.process_time(), time.perf_counter()
            for action in actions:
                sim.step(action)
            cpu_rates.append(steps / max(time.process_time() - cpu, 1e-9))
            wall_rates.append(steps / (time.perf_counter() - wall))
    return {"scene": scene, "size": size, "modalities": list(modalities), "seg_backend": seg_backend, "steps": steps,
            "best_steps_per_s": round(max(cpu_rates), 1), "median_steps_per_s": round(statistics.median(cpu_rates), 1),
            "wall_median_steps_per_s": round(statistics.median(wall_rates), 1)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    results = []

    def run(*a, **k):
        row = measure(*a, **k)
        results.append(row)
        print(f"{row['scene']:12s} {row['size']:4d} {'+'.join(row['modalities']) or 'none':24s} {row['seg_backend']:8s}"
              f" best {row['best_steps_per_s']:9.1f}  median {row['median_steps_per_s']:9.1f} steps/s", flush=True)

    for scene in ROOMS:  # the default resolution, every mode, three rooms
        for modalities in MODES.values():
            run(scene, DEFAULT_WIDTH, modalities, args.steps, args.repeats)
        run(scene, DEFAULT_WIDTH, MODES["depth+seg"], max(20, args.steps // 10), args.repeats, seg_backend="raycast")
    for size in RESOLUTIONS:  # the curve against resolution
        for name in ("depth+seg", "depth+seg+rgb"):
            run("FloorPlan1", size, MODES[name], args.steps, args.repeats)
    machine = {"cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(),
               "load_average_1min": round(os.getloadavg()[0], 2), "mujoco": mujoco.__version__,
               "python": platform.python_version(), "LP_NUM_THREADS": os.environ["LP_NUM_THREADS"],
               "MUJOCO_GL": os.environ["MUJOCO_GL"], "default_resolution": DEFAULT_WIDTH}
    (HERE / "results.json").write_text(json.dumps({"machine": machine, "results": results}, indent=2) + "\n")
    write_markdown(machine, results)


def write_markdown(machine: dict, results: list[dict]) -> None:
    lines = ["# Kitchen simulator: primitive steps per second, one core", "",
             "Command: `.venv/bin/python benchmarks/sim/steps_per_second.py` "
             f"(mujoco {machine['mujoco']}, MUJOCO_GL={machine['MUJOCO_GL']}, Mesa llvmpipe with "
             f"LP_NUM_THREADS={machine['LP_NUM_THREADS']}, no GPU; {machine['cores']} cores, 1-minute load "
             f"average {machine['load_average_1min']} at the end of the run, "
             f"{'so other jobs shared the cores' if machine['load_average_1min'] > 1.5 else 'otherwise idle'}). "
             "Steps per second of CPU time (per core), best (median) of the repeats; results.json also has "
             "the wall-clock rate.", "",
             f"## Default resolution ({machine['default_resolution']} x {machine['default_resolution']}), three rooms", "",
             "| room | none | depth+seg (GL) | depth+seg+rgb (GL) | depth+seg (mj_multiRay) |", "|---|---|---|---|---|"]
    default = machine["default_resolution"]
    for scene in ROOMS:
        def cell(modalities, backend="gl"):
            row = next(r for r in results if r["scene"] == scene and r["size"] == default
                       and r["modalities"] == list(modalities) and r["seg_backend"] == backend)
            return f"{row['best_steps_per_s']:,.0f} ({row['median_steps_per_s']:,.0f})"
        lines.append(f"| {scene} | {cell(())} | {cell(MODES['depth+seg'])} | {cell(MODES['depth+seg+rgb'])} | "
                     f"{cell(MODES['depth+seg'], 'raycast')} |")
    lines += ["", "## Against resolution (FloorPlan1, GL)", "", "| size | depth+seg | depth+seg+rgb |", "|---|---|---|"]
    for size in RESOLUTIONS:
        cells = []
        for name in ("depth+seg", "depth+seg+rgb"):
            row = next(r for r in results if r["scene"] == "FloorPlan1" and r["size"] == size
                       and r["modalities"] == list(MODES[name]) and r["seg_backend"] == "gl")
            cells.append(f"{row['best_steps_per_s']:,.0f} ({row['median_steps_per_s']:,.0f})")
        lines.append(f"| {size} x {size} | {cells[0]} | {cells[1]} |")
    (HERE / "results.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
