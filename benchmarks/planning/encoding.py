"""How the number of locations drives the cost of a cold call (translation dominates).

Fast Downward grounds one GotoLocation per ordered pair of locations, each with
a conditional effect per receptacle, so a cold call grows with locations^2 x
receptacles. The problem writer already writes only the locations that matter
(the agent's and the receptacles' opening positions); this measures what it is
worth when receptacles share opening positions, as AI2-THOR's kitchens do
(about 0.7 positions per receptacle, `hiprl/data/layouts/*-openable.json`).

    python benchmarks/planning/encoding.py      # writes encoding.json and encoding.md here
"""

from __future__ import annotations

import json
import statistics
from pathlib import Path

from hiprl.planning import FastDownwardPlanner, build_problem, load_domain
from hiprl.planning.backends.fast_downward import GREEDY_SEARCH
from hiprl.planning.examples import example_state

HERE = Path(__file__).resolve().parent
SHARES = (1.0, 0.7, 0.35)  # opening positions per receptacle


def main() -> None:
    domain = load_domain()
    rows = []
    for receptacles in (20, 40, 80):
        for share in SHARES:
            positions = max(1, round(receptacles * share))
            times, warm = [], []
            for seed in range(3):
                state = example_state(receptacles, seed=seed, positions=positions)
                problem = build_problem(state, "iqa_counting", object_type="Mug").text
                planner = FastDownwardPlanner(search=GREEDY_SEARCH, improve_checks=0, reuse_plan=False)
                times.append(planner.solve(domain, problem).seconds * 1000)
                warm.append(planner.solve(domain, problem).seconds * 1000)  # translation reused
                planner.close()
            rows.append(
                dict(
                    receptacles=receptacles,
                    positions=positions,
                    cold_ms=statistics.median(times),
                    cached_translation_ms=statistics.median(warm),
                )
            )
            print(rows[-1], flush=True)
    (HERE / "encoding.json").write_text(json.dumps(rows, indent=1))
    lines = [
        "# Cold call cost against the number of locations",
        "",
        "Lazy greedy FF search, counting goal, median of 3 seeds, ms. "
        "`python benchmarks/planning/encoding.py`.",
        "",
        "| receptacles | opening positions | cold call (translate + search) "
        "| translation reused (search only) |",
        "|---|---|---|---|",
    ]
    lines += [
        f"| {r['receptacles']} | {r['positions']} | {r['cold_ms']:.0f} | {r['cached_translation_ms']:.0f} |"
        for r in rows
    ]
    (HERE / "encoding.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
