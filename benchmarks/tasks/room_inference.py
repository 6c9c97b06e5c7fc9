"""How often the Answerer's room inference names a piece of furniture's true room type.

    python benchmarks/tasks/room_inference.py --out benchmarks/tasks/room_inference.md

For every house of a split, the knowledge an agent would have once it had seen everything: the
true free-space grid (`navigation=gt`'s), every cell seen, and a record of every piece of furniture and every
doorway with its layout box and the pose it is looked at from (as GT detections give them).
Each piece of furniture's room type is then inferred (`hiprl.controllers.answerer.room_of`)
three ways: from the furniture within ROOM_RADIUS of it (no map: every region unknown); from
the furniture of its map region (free cells split at the doorways, hiprl.knowledge.rooms);
and the same with the furniture's records carrying no interaction pose, as a learned
detector's do, but the pose they were seen from: the reachable cell farthest from it, within
SIGHT_RANGE, whose line of sight to it passes walls only in doorways (often a cell in
another room, the hardest case for the sight line to place). This is the ceiling of each rule: in an
episode the agent knows only part of the house.
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path

import numpy as np

from hiprl.controllers.agents import give_receptacles
from hiprl.controllers.answerer import ROOM_RADIUS, room_of, room_regions
from hiprl.knowledge import Box3D, GridFrame, KnowledgeState
from hiprl.ontology import DOORWAY
from hiprl.sim.house_layout import DOOR_WIDTH, HOUSE_SPLITS, HouseLayout, generate_house
from hiprl.sim.types import GRID_SIZE, AgentPose

GRID_MARGIN = 3  # cells around the floor, as the agents' knowledge has
SIGHT_RANGE = 5.0  # metres: how far off a viewer may stand


def farthest_viewer(layout: HouseLayout, box: Box3D) -> AgentPose | None:
    """The reachable cell farthest from the box, within SIGHT_RANGE, whose floor line to the
    box's centre passes walls only in a doorway's opening (other objects do not occlude in
    the houses, hiprl.sim.house_layout)."""
    centre = np.array([(box.min[0] + box.max[0]) / 2, (box.min[2] + box.max[2]) / 2])
    distances = np.linalg.norm(layout.floor - centre, axis=1)
    doorways = np.array([doorway.center for doorway in layout.doorways])
    for index in np.argsort(-distances):
        if distances[index] > SIGHT_RANGE:
            continue
        steps = int(np.ceil(distances[index] / (GRID_SIZE / 4))) + 1
        points = layout.floor[index] + np.linspace(0.0, 1.0, steps)[:, None] * (centre - layout.floor[index])
        rooms = [layout.room_at(x, z) for x, z in points]
        crossings = [k for k in range(1, steps) if rooms[k] != rooms[k - 1]]
        in_opening = [(np.abs(doorways - points[k]).max(axis=1) <= DOOR_WIDTH / 2).any() for k in crossings]
        if all(in_opening):
            return AgentPose(x=float(layout.floor[index][0]), z=float(layout.floor[index][1]), rotation=0, horizon=0)
    return None


def viewer_scores(regions, furniture, own_poses: dict[str, AgentPose]) -> Counter:
    """How many records have a viewer, and how many were seen from another region than their own
    (the region of their interaction pose)."""
    scores: Counter = Counter()
    for known in furniture:
        viewer = known.record.seen_from
        if viewer is None:
            continue
        scores["sight_viewers"] += 1
        own = own_poses[known.record.instance_id].cell
        scores["sight_other_region"] += (regions.labels[regions.frame.index(viewer.cell)]
                                         != regions.labels[regions.frame.index(own)])
        scores["sight_placed_right"] += regions.region_of(known) == regions.labels[regions.frame.index(own)]
    return scores


def house_scores(index: int, split: str) -> Counter:
    layout = generate_house(index, split)
    room_types = {room.room_id: room.room_type for room in layout.rooms}
    true_room = {obj.object_id: room_types[obj.room] for obj in layout.objects}
    scores: Counter = Counter()
    for rule in ("radius", "regions", "sight"):
        knowledge = KnowledgeState(GridFrame.around(layout.floor, margin=GRID_MARGIN))
        view = knowledge.view
        frame = view.space.frame
        if rule != "radius":
            space = knowledge.claim_space()
            space.set_cells(frame.grid_of_cells(layout.floor))
            space.mark_seen(np.ones(frame.shape, dtype=bool))
        detections = knowledge.claim_detections()
        if rule == "sight":
            give_receptacles(detections, [spec for spec in layout.receptacles if spec.iquad_type == DOORWAY])
            for spec in layout.receptacles:
                if spec.iquad_type != DOORWAY:
                    box = Box3D.from_centre(spec.center, spec.size)
                    detections.add_receptacle(spec.iquad_type, box, 1.0, spec.object_id, spec.openable, None,
                                              seen_from=farthest_viewer(layout, box))
        else:
            give_receptacles(detections, layout.receptacles)
        furniture = [k for k in view.receptacles() if k.receptacle_class != DOORWAY]
        regions = room_regions(view)
        if rule == "regions":
            scores["regions_found"] += regions.count
            scores["rooms"] += len(layout.rooms)
        if rule == "sight":
            scores += viewer_scores(regions, furniture, {spec.object_id: spec.opening_pose for spec in layout.receptacles})
        for known in furniture:
            scores[f"{rule}_right"] += room_of(known, furniture, regions) == true_room[known.record.instance_id]
            scores[f"{rule}_total"] += 1
    return scores


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--split", default="unseen", choices=sorted(HOUSE_SPLITS))
    parser.add_argument("--out", type=Path, default=None, help="markdown file to write")
    args = parser.parse_args()
    totals: Counter = Counter()
    for index in range(HOUSE_SPLITS[args.split]):
        totals += house_scores(index, args.split)
    lines = [
        f"# Room inference on the {HOUSE_SPLITS[args.split]} {args.split} houses, everything known",
        "",
        "`python benchmarks/tasks/room_inference.py --out benchmarks/tasks/room_inference.md`",
        "",
        "| rule | furniture | room type right |",
        "|---|---|---|",
    ]
    for rule, name in (("radius", f"furniture within {ROOM_RADIUS:g} m"), ("regions", "furniture of its map region"),
                       ("sight", f"the same, placed by the line of sight from up to {SIGHT_RANGE:g} m")):
        right, total = totals[f"{rule}_right"], totals[f"{rule}_total"]
        lines.append(f"| {name} | {total} | {right / total:.1%} |")
    lines += ["", f"Map regions found: {totals['regions_found']} for {totals['rooms']} rooms.",
              "", (f"Line of sight: {totals['sight_viewers']} of {totals['sight_total']} pieces of furniture have a "
                   f"viewer in range; {totals['sight_other_region']} of those are seen from another region than their "
                   f"own, and {totals['sight_placed_right']} are placed in their own region.")]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
