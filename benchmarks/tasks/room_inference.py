"""How often the Answerer's room inference names a piece of furniture's true room type.

    python benchmarks/tasks/room_inference.py --out benchmarks/tasks/room_inference.md

For every house of a split, the knowledge an agent would have once it had seen everything: the
true free-space grid (`navigation=gt`'s), every cell seen, and a record of every piece of furniture and every
doorway with its layout box and the pose it is looked at from (as GT detections give them).
Each piece of furniture's room type is then inferred (`hiprl.controllers.answerer.room_of`)
two ways: from the furniture within ROOM_RADIUS of it (no map: every region unknown), and from
the furniture of its map region (free cells split at the doorways, hiprl.knowledge.rooms).
This is the ceiling of each rule: in an episode the agent knows only part of the house.
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path

import numpy as np

from hiprl.controllers.agents import give_receptacles
from hiprl.controllers.answerer import ROOM_RADIUS, room_of, room_regions
from hiprl.knowledge import GridFrame, KnowledgeState
from hiprl.ontology import DOORWAY
from hiprl.sim.house_layout import HOUSE_SPLITS, generate_house

GRID_MARGIN = 3  # cells around the floor, as the agents' knowledge has


def house_scores(index: int, split: str) -> Counter:
    layout = generate_house(index, split)
    room_types = {room.room_id: room.room_type for room in layout.rooms}
    true_room = {obj.object_id: room_types[obj.room] for obj in layout.objects}
    scores: Counter = Counter()
    for mapped in (False, True):
        knowledge = KnowledgeState(GridFrame.around(layout.floor, margin=GRID_MARGIN))
        view = knowledge.view
        if mapped:
            space = knowledge.claim_space()
            space.set_cells(view.space.frame.grid_of_cells(layout.floor))
            space.mark_seen(np.ones(view.space.frame.shape, dtype=bool))
        give_receptacles(knowledge.claim_detections(), layout.receptacles)
        furniture = [k for k in view.receptacles() if k.receptacle_class != DOORWAY]
        regions = room_regions(view)
        rule = "regions" if mapped else "radius"
        if mapped:
            scores["regions_found"] += regions.count
            scores["rooms"] += len(layout.rooms)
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
    for rule, name in (("radius", f"furniture within {ROOM_RADIUS:g} m"), ("regions", "furniture of its map region")):
        right, total = totals[f"{rule}_right"], totals[f"{rule}_total"]
        lines.append(f"| {name} | {total} | {right / total:.1%} |")
    lines += ["", f"Map regions found: {totals['regions_found']} for {totals['rooms']} rooms."]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
