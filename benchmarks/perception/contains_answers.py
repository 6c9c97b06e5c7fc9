"""Why the learned agent answers "no" to IQA contains questions whose answer is "yes".

    python benchmarks/perception/contains_answers.py --episodes 200 --out benchmarks/perception/contains_answers_iqa

Runs Planner Only with `perception=learned` (IQA's composed settings, so its score floor) on the
contains questions among the evaluation's first unseen IQA episodes ("Is there a tomato in the
fridge?") and sorts each false "no" by what the agent's knowledge held at the end: no receptacle
of the container class ever recorded; some recorded but not all checked, with the failures the
Planner controller recorded acting on them ("nothing of it in view to act on", "out of reach",
...); every one checked, yet no object of the class recorded in one. Episodes, configs and the
agent are the evaluation's (`python -m hiprl task=iqa controller=planner_only perception=learned`),
so the counts are exact and the same on any machine. Writes `<out>.md` and `<out>.json`.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

from planner_episodes import evaluation_episodes, planner_only

NEVER_RECORDED = "no receptacle of the class recorded"
NOT_ALL_CHECKED = "some recorded, not all checked"
ALL_CHECKED = "every one recorded checked, the object not recorded in one"


def contains_outcomes(episodes: int, overrides: list[str]) -> list[dict]:
    """One row per contains question among the first `episodes`: its answer, and what the agent
    knew of the container class's receptacles when it answered."""
    cfg, task, agent = planner_only("iqa", ["perception=learned", *overrides])
    rows = []
    for episode, simulator in evaluation_episodes(cfg, task, episodes):
        if episode.type != "contains":
            continue
        outcome = agent.run_episode(simulator, task, episode)
        knowledge = outcome.knowledge
        containers = [k for k in knowledge.receptacles() if k.receptacle_class == episode.container]
        ids = {k.record_id for k in containers}
        failures = [failure.split(": ", 1)[1] for entry in outcome.trace for failure in entry.get("failures", [])
                    if ids & set(failure.split(": ", 1)[0].strip("()").split())]
        rows.append({"scene": episode.scene, "seed": episode.seed, "object": episode.object,
                     "container": episode.container, "truth": episode.answer, "answer": outcome.answer,
                     "recorded": len(containers), "checked": sum(k.status.checked for k in containers),
                     "unreachable": sum(k.status.unreachable for k in containers), "failures": failures})
    return rows


def category(row: dict) -> str:
    if row["recorded"] == 0:
        return NEVER_RECORDED
    return ALL_CHECKED if row["checked"] == row["recorded"] else NOT_ALL_CHECKED


def markdown(rows: list[dict], episodes: int) -> str:
    false_no = [r for r in rows if r["truth"] is True and r["answer"] is False]
    right = sum(r["truth"] == r["answer"] for r in rows)
    by_category = Counter(category(r) for r in false_no)
    by_container = Counter((r["container"], category(r)) for r in false_no)
    failures = Counter(f for r in false_no for f in r["failures"])
    lines = [f"# False \"no\" on IQA contains questions: Planner Only, learned perception, first {episodes} unseen episodes",
             "", f"`python benchmarks/perception/contains_answers.py --episodes {episodes}`", "",
             (f"{len(rows)} contains questions, {right} answered right, {len(false_no)} false \"no\", "
              f"{sum(r['truth'] is False and r['answer'] is True for r in rows)} false \"yes\"."), "",
             "| false \"no\": what the agent knew of the container class | episodes |", "|---|---|",
             *(f"| {name} | {by_category.get(name, 0)} |" for name in (NEVER_RECORDED, NOT_ALL_CHECKED, ALL_CHECKED)),
             "", "| container class | category | episodes |", "|---|---|---|",
             *(f"| {container} | {name} | {count} |" for (container, name), count in sorted(by_container.items())),
             "", "Failures recorded acting on a receptacle of the container class, in those episodes:", "",
             "| failure | times |", "|---|---|",
             *(f"| {failure} | {count} |" for failure, count in failures.most_common())]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--override", nargs="*", default=[], help="further config overrides, e.g. perception.min_score=0.2")
    parser.add_argument("--out", type=Path, default=None, help="path prefix for the .md and .json")
    args = parser.parse_args()
    rows = contains_outcomes(args.episodes, args.override)
    text = markdown(rows, args.episodes)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(json.dumps({"episodes": args.episodes, "overrides": args.override,
                                                             "questions": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
