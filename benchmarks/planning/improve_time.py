"""How long the route improver takes on lama-first's plans for the example kitchens, and what it
saves.

    python benchmarks/planning/improve_time.py --out benchmarks/planning/improve_time.json

For each kitchen (hiprl.planning.examples.example_state, counting goal for Mug) the default
planner's lama-first plan and SAS task are taken from one call, then `improve_plan` is timed
alone on them (the median of `--repeats` runs, each on a fresh parse of the SAS task, so that
no cache of an earlier run helps), with its default budget of plan checks.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from hiprl.planning import DOMAIN_PATH, FastDownwardPlanner, build_problem, load_domain
from hiprl.planning.backends import fast_downward
from hiprl.planning.examples import example_state
from hiprl.planning.improve import DEFAULT_MAX_CHECKS, improve_plan
from hiprl.planning.sas import SasTask

SIZES = [(20, 14), (40, 28), (80, 56)]  # (receptacles, opening positions)


def searched_plans(seeds: int) -> list[dict]:
    """The SAS task text and lama-first plan of each kitchen, as the default planner improves them."""
    found: list[dict] = []
    improve = fast_downward.improve_plan

    def keep(task, plan, checks, state):
        found.append({"sas": task.with_init(task.init if state is None else state), "plan": list(plan)})
        return improve(task, plan, checks, state)

    fast_downward.improve_plan = keep
    try:
        domain = load_domain(DOMAIN_PATH)
        for receptacles, positions in SIZES:
            for seed in range(seeds):
                planner = FastDownwardPlanner()
                state = example_state(receptacles, seed=seed, positions=positions)
                planner.solve(domain, build_problem(state, "iqa_counting", object_type="Mug").text)
                planner.close()
                found[-1].update(receptacles=receptacles, positions=positions, seed=seed)
    finally:
        fast_downward.improve_plan = improve
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    rows = []
    print("| receptacles / positions | seed | plan steps | searched cost | improved cost | improve ms |")
    print("|---|---|---|---|---|---|")
    for case in searched_plans(args.seeds):
        times, result = [], None
        for _ in range(args.repeats):
            task = SasTask(case["sas"])
            start = time.perf_counter()
            result = improve_plan(task, case["plan"], DEFAULT_MAX_CHECKS)
            times.append(time.perf_counter() - start)
        searched = SasTask(case["sas"]).plan_cost([task.by_name[name] for name in case["plan"]])
        row = {key: case[key] for key in ("receptacles", "positions", "seed")}
        row.update(plan_steps=len(case["plan"]), searched_cost=searched, improved_cost=result[1],
                   improve_ms=round(statistics.median(times) * 1000, 1))
        rows.append(row)
        print(f"| {row['receptacles']} / {row['positions']} | {row['seed']} | {row['plan_steps']} | {searched} | "
              f"{row['improved_cost']} | {row['improve_ms']} |", flush=True)
    if args.out:
        args.out.write_text(json.dumps({"checks": DEFAULT_MAX_CHECKS, "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
