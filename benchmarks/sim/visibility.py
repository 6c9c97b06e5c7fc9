"""How well the inferred rooms serve the agent: is every receptacle seen from its opening
pose, and every spawned object from its receptacle's opening pose (opened)?

    .venv/bin/python benchmarks/sim/visibility.py [--size 64] [--seeds 3]

"Seen" is the simulator's `visible` flag: in the segmentation image at the given
resolution and within reach. Writes visibility.json and visibility.md beside this
script, listing every miss.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import hiprl  # noqa: F401  (MUJOCO_GL)
from hiprl.sim.kitchen import DEFAULT_WIDTH, KitchenSimulator
from hiprl.sim.layout import SCENES
from hiprl.sim.types import Action

HERE = Path(__file__).resolve().parent


def audit(scene: str, size: int, seeds: int) -> dict:
    receptacle_misses, object_misses, objects = [], [], 0
    with KitchenSimulator(scene, size, size) as sim:
        sim.reset(0)
        for spec in sim.layout.receptacles:
            sim.teleport(spec.opening_pose)
            if spec.openable:
                sim.step(Action("OpenObject", spec.object_id), ())
            if not sim.metadata().object(spec.object_id).visible:
                receptacle_misses.append(spec.object_id)
            if spec.openable:
                sim.step(Action("CloseObject", spec.object_id), ())
        for seed in range(seeds):
            sim.reset(seed)
            for obj in [o for o in sim.metadata().objects if not o.is_receptacle]:
                spec = sim.layout.receptacle(obj.parent)
                sim.teleport(spec.opening_pose)
                if spec.openable:
                    sim.step(Action("OpenObject", spec.object_id), ())
                objects += 1
                if not sim.metadata().object(obj.object_id).visible:
                    object_misses.append(f"seed {seed}: {obj.object_id} in {obj.parent}")
                if spec.openable:
                    sim.step(Action("CloseObject", spec.object_id), ())
    return {"scene": scene, "receptacles": len(sim.layout.receptacles), "receptacle_misses": receptacle_misses,
            "objects": objects, "object_misses": object_misses}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=DEFAULT_WIDTH)
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    rooms = [audit(scene, args.size, args.seeds) for scene in SCENES]
    receptacles = sum(r["receptacles"] for r in rooms)
    objects = sum(r["objects"] for r in rooms)
    missed_receptacles = sum(len(r["receptacle_misses"]) for r in rooms)
    missed_objects = sum(len(r["object_misses"]) for r in rooms)
    summary = {"size": args.size, "seeds": args.seeds, "receptacles": receptacles,
               "receptacles_seen": receptacles - missed_receptacles, "objects": objects,
               "objects_seen": objects - missed_objects}
    (HERE / "visibility.json").write_text(json.dumps({"summary": summary, "rooms": rooms}, indent=2) + "\n")
    lines = ["# Kitchen simulator: what the opening poses see", "",
             f"Command: `.venv/bin/python benchmarks/sim/visibility.py --size {args.size} --seeds {args.seeds}` "
             f"({args.size} x {args.size} images, episodes 0..{args.seeds - 1} of all 30 rooms).", "",
             f"- Receptacles seen from their opening pose (opened): {receptacles - missed_receptacles} / {receptacles} "
             f"({100 * (1 - missed_receptacles / receptacles):.1f}%)",
             f"- Small objects seen from their receptacle's opening pose (opened): {objects - missed_objects} / {objects} "
             f"({100 * (1 - missed_objects / objects):.1f}%)", "", "## Misses", ""]
    for room in rooms:
        for miss in room["receptacle_misses"]:
            lines.append(f"- {room['scene']}: receptacle {miss}")
        for miss in room["object_misses"]:
            lines.append(f"- {room['scene']} {miss}")
    (HERE / "visibility.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines[:7]))


if __name__ == "__main__":
    main()
