"""EQA's questions: split sizes, question types, answer distributions, the entropy filter, the
Language Only accuracy, generation times and the start poses of the unseen split.

    python benchmarks/tasks/eqa_questions.py   # writes results/eqa/questions.md

Generation is timed from a fresh process's empty caches: the training houses are generated
once, for the entropy filter's statistics, and reused by the training split.
"""

from __future__ import annotations

import functools
import os
import platform
import time
from collections import Counter
from pathlib import Path

from hiprl.sim.house_layout import EQA_START_ACTIONS, HOUSE_SPLITS
from hiprl.tasks import eqa

RESULT = Path(__file__).resolve().parents[2] / "results" / "eqa" / "questions.md"
SHOWN_ANSWERS = 12  # most frequent answers listed per type
NOTES = [
    ("- Location questions are few: in our houses most classes stand in one or two room types with one "
     "of them far the likeliest (a sofa in the living room 547 times in 551), so the entropy filter keeps "
     "location questions only for the classes that spread over rooms (plant, chair, washer)."),
    ("- Colour answers follow each class's palette in hiprl.sim.house_layout.CLASS_COLOURS (appliances "
     "white/grey/black), which is why white, black and grey lead. The narrowest palettes have three "
     "colours (1.58 bits), so the entropy filter drops few colour questions: those that few training "
     "houses ask, whose answers there happen to be uneven."),
    ("- Every preposition of EQA V1 is asked, `next to` most: what stands on or hangs over furniture is "
     "one of three classes (hiprl.sim.house_layout.THINGS_ON_FURNITURE) on or over one of eight, so few "
     "such question texts reach the entropy filter's 1.5 bits; those that do are answered by a third each."),
]


def timed(make):
    """(result, wall seconds, CPU seconds of this process)."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = make()
    return result, time.perf_counter() - wall, time.process_time() - cpu


def percent(part: int, whole: int) -> str:
    return f"{100 * part / whole:.1f}%" if whole else "-"


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    return [f"| {' | '.join(row)} |" for row in [header, ["---"] * len(header), *rows]]


def rules() -> list[str]:
    kept, answers = eqa.kept_questions(), eqa.training_answers()
    types = "; ".join(f'`{t}` "{eqa.TEMPLATES[t]}"' for t in eqa.QUESTION_TYPES)
    blacklists = "; ".join(f"{t}: {', '.join(c) or 'none'}" for t, c in eqa.BLACKLISTS.items())
    return [
        "## Rules and thresholds", "",
        f"- Types: {types}.",
        (f"- Relations: {', '.join(eqa.RELATIONS)}. Next to: two objects on the floor of one room, footprints "
        f"at most {eqa.NEXT_TO_GAP} m apart; on / below: footprints overlapping, the upper one's bottom at most "
        f"{eqa.ON_GAP} m over the lower one's top (a thing standing on furniture); above / under: the same, "
        "higher (a thing hung on the wall over furniture). Exactly one such object."),
        ("- Uniqueness: location and color ask about a class that occurs once in the house; color_room and "
        "relate about a class that occurs once in a room whose type names one room of the house."),
        f"- Blacklists: {blacklists}.",
        (f"- Entropy filter, per question text over the training houses: kept where asked in at least "
        f"{eqa.MIN_HOUSES} training houses with an answer entropy of at least {eqa.MIN_ANSWER_ENTROPY} bits "
        f"({len(kept)} of {len(answers)} question texts kept)."),
        ("- Where a split yields more kept questions than EQA V1 had, a seeded sample (seed 0) of EQA V1's "
        "size is taken."),
    ]


def main() -> None:
    load = os.getloadavg()[0]
    timings = []
    _, wall, cpu = timed(eqa.training_answers)
    timings.append(["entropy statistics (all 648 training houses)", f"{wall:.1f}", f"{cpu:.1f}"])
    episodes = {}
    for split in HOUSE_SPLITS:
        episodes[split], wall, cpu = timed(functools.partial(eqa.eqa_episodes, split))
        timings.append([f"eqa_episodes({split!r}), statistics cached", f"{wall:.1f}", f"{cpu:.1f}"])
    unseen = episodes["unseen"]
    _, wall, cpu = timed(lambda: [e.shortest_path_length for e in unseen])
    timings.append([f"start poses of the {len(unseen)} unseen episodes", f"{wall:.1f}", f"{cpu:.1f}"])
    start_lengths = Counter(e.shortest_path_length for e in unseen)

    kept = eqa.kept_questions()
    sizes, language_only = [], []
    for split, houses in HOUSE_SPLITS.items():
        asked = list(eqa.split_questions(split))
        per_type = Counter(e.type for e in episodes[split])
        right = Counter(e.type for e in episodes[split] if eqa.language_only_answer(e.question) == e.answer)
        sizes.append([split, str(houses), str(len(asked)), str(sum(a.question in kept for a in asked)),
                      f"{len(episodes[split])} ({eqa.SPLIT_SIZES[split]})"]
                     + [str(per_type[t]) for t in eqa.QUESTION_TYPES])
        language_only.append([split] + [percent(right[t], per_type[t]) for t in eqa.QUESTION_TYPES]
                             + [percent(sum(right.values()), len(episodes[split]))])
    relations = [[split] + [str(sum(e.relation == r for e in episodes[split])) for r in eqa.RELATIONS]
                 for split in HOUSE_SPLITS]
    distributions = []
    for split, made in episodes.items():
        for question_type in eqa.QUESTION_TYPES:
            counts = Counter(e.answer for e in made if e.type == question_type)
            total = sum(counts.values())
            top = counts.most_common(SHOWN_ANSWERS)
            shown = ", ".join(f"{answer} {percent(n, total)}" for answer, n in top)
            more = f", {len(counts) - SHOWN_ANSWERS} more" if len(counts) > SHOWN_ANSWERS else ""
            distributions.append(f"- {split} {question_type} ({total} questions, {len(counts)} answers): "
                                 f"{shown}{more}")
    lengths = ", ".join(f"{n} actions: {count}" for n, count in sorted(start_lengths.items()))
    lines = [
        "# EQA questions", "",
        (f"Machine: {platform.machine()}, {os.cpu_count()} cores, load average {load:.1f} at the start. "
        "Command: `python benchmarks/tasks/eqa_questions.py` (writes this file)."), "",
        *rules(), "", "## Split sizes", "",
        *table(["split", "houses", "questions before the filter", "after", "episodes (EQA V1's)",
                *eqa.QUESTION_TYPES], sizes), "",
        "Relate questions by preposition:", "", *table(["split", *eqa.RELATIONS], relations), "",
        "## Language Only", "",
        "The most frequent training answer of each question text (`eqa.language_only_answer`).", "",
        *table(["split", *eqa.QUESTION_TYPES, "all"], language_only), "",
        "## Answer distributions of the episodes", "", *distributions, "",
        "## Start poses", "",
        (f"Shortest path from the start pose to a pose that sees the subject, over the {len(unseen)} unseen "
        f"episodes (EQA_START_ACTIONS = {EQA_START_ACTIONS}): {lengths}."), "",
        "## Generation time", "",
        ("Wall seconds grow with whatever else the machine runs; CPU seconds are this process's own. Start "
        "poses are found on first use of `EQAEpisode.start_pose`, not by `eqa_episodes`."), "",
        *table(["step", "wall s", "CPU s"], timings), "",
        "## How it differs from EQA V1", "", *NOTES,
    ]
    RESULT.parent.mkdir(parents=True, exist_ok=True)
    RESULT.write_text("\n".join(lines) + "\n")
    print(RESULT.read_text())


if __name__ == "__main__":
    main()
