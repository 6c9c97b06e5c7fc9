"""Where a one-shot `hiprl.planning.solve()` spends its time, stage by stage.

    python benchmarks/planning/one_shot.py --out benchmarks/planning/one_shot

A one-shot call is a problem the warm backend has not seen: `solve()` keeps its
translator worker between calls (warmed here on another kitchen, untimed), but
the new kitchen's objects mean a fresh translation, search and route
improvement. Each example kitchen (hiprl.planning.examples.example_state, the
counting goal for Mug, seeds 0 to 4) is solved `--repeats` times, the backend
told to forget its translations and plans before each (`reset()`, its worker
kept warm), and the fastest of those calls is kept; the stages are timed by
wrapping the backend's own functions (wall time, milliseconds):

- checks: normalising both texts and the goal-already-holds check (in `Planner.solve`)
- relevance: cutting the domain to what the goal can need, and splitting the problem for reuse
- translate: the request to the translator worker and its reply (the worker's grounding)
- sas read: parsing the SAS file the worker wrote into the reusable task
- search: the `downward` process, start to exit; `downward own` is the total time it reports
  itself, so `search` minus it is starting, loading and ending the process
- improve: the route improver
- rest: what the wrappers do not cover (temporary files, writing PDDL, the result)

Run it on an otherwise idle machine: every figure is wall time.
"""

from __future__ import annotations

import argparse
import functools
import json
import re
import time
from pathlib import Path
from statistics import median

import hiprl.planning
from hiprl.planning import DOMAIN_PATH, build_problem, load_domain, solve
from hiprl.planning.backends import base, fast_downward
from hiprl.planning.examples import example_state

SIZES = [(10, 7), (20, 14), (40, 28), (80, 56)]  # (receptacles, opening positions)
SEEDS = range(5)
STAGES = ("checks", "relevance", "translate", "sas read", "search", "downward own", "improve", "rest")
_OWN_TIME = re.compile(r"Total time: ([0-9.]+)s")


class StageClock:
    """Wall time per stage of the current call, from wrappers around the backend's functions."""

    def __init__(self):
        self.seconds: dict[str, float] = {}

    def add(self, stage: str, seconds: float) -> None:
        self.seconds[stage] = self.seconds.get(stage, 0.0) + seconds

    def wrap(self, owner, name: str, stage: str, after=None) -> None:
        function = getattr(owner, name)

        @functools.wraps(function)
        def timed(*args, **kwargs):
            started = time.perf_counter()
            value = function(*args, **kwargs)
            self.add(stage, time.perf_counter() - started)
            if after:
                after(value)
            return value

        setattr(owner, name, timed)


def install(clock: StageClock) -> None:
    def own_time(outcome) -> None:
        match = _OWN_TIME.search(outcome.output)
        if match:
            clock.add("downward own", float(match.group(1)))

    for name in ("normalise_domain", "normalise_problem", "goal_holds_initially"):
        clock.wrap(base, name, "checks")
    clock.wrap(fast_downward, "relevant_domain", "relevance")
    clock.wrap(fast_downward, "split_problem", "relevance")
    clock.wrap(fast_downward._TranslatorWorker, "translate", "translate")
    clock.wrap(fast_downward, "ReusableTask", "sas read")
    clock.wrap(fast_downward, "run_process", "search", after=own_time)
    clock.wrap(fast_downward, "improve_plan", "improve")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="write OUT.json and OUT.md")
    parser.add_argument("--repeats", type=int, default=3, help="calls a kitchen; the fastest is kept")
    args = parser.parse_args()
    clock = StageClock()
    install(clock)
    domain = load_domain(DOMAIN_PATH)

    def kitchen(receptacles: int, positions: int, seed: int) -> str:
        return build_problem(example_state(receptacles, seed=seed, positions=positions), "iqa_counting",
                             object_type="Mug").text

    solve(domain, kitchen(10, 7, 99))  # starts the backend and its worker, untimed
    rows = []
    for receptacles, positions in SIZES:
        for seed in SEEDS:
            problem = kitchen(receptacles, positions, seed)
            calls = []
            for _ in range(args.repeats):
                for backend in hiprl.planning._WARM_BACKENDS.values():
                    backend.reset()  # a problem it has not seen: translated, searched and improved afresh
                clock.seconds.clear()
                result = solve(domain, problem)
                stages = {stage: 1000 * clock.seconds.get(stage, 0.0) for stage in STAGES}
                stages["rest"] = 1000 * result.seconds - sum(v for k, v in stages.items() if k != "downward own")
                calls.append((result, stages))
            result, stages = min(calls, key=lambda call: call[0].seconds)
            rows.append({"receptacles": receptacles, "positions": positions, "seed": seed,
                         "status": result.status.value, "cost": result.cost, "total_ms": 1000 * result.seconds,
                         "stages_ms": stages, "all_totals_ms": [round(1000 * call[0].seconds, 1) for call in calls]})
            print(f"{receptacles}/{positions} seed {seed}: {1000 * result.seconds:.0f} ms", flush=True)

    lines = [
        "| receptacles / positions | total | " + " | ".join(STAGES) + " |",
        "|---|---|" + "---|" * len(STAGES),
    ]
    for receptacles, positions in SIZES:
        mine = [row for row in rows if (row["receptacles"], row["positions"]) == (receptacles, positions)]
        cells = [f"{median(row['stages_ms'][stage] for row in mine):.0f}" for stage in STAGES]
        lines.append(f"| {receptacles} / {positions} | **{median(row['total_ms'] for row in mine):.0f}** | "
                     + " | ".join(cells) + " |")
    table = "\n".join(lines)
    print(table)
    if args.out:
        args.out.with_suffix(".json").write_text(json.dumps(rows, indent=1) + "\n")
        args.out.with_suffix(".md").write_text(
            "# One-shot `solve()`, stage by stage (median of 5 kitchens a size, each the fastest of "
            f"{args.repeats} calls; wall ms)\n\n"
            "    python benchmarks/planning/one_shot.py --out benchmarks/planning/one_shot\n\n" + table + "\n"
        )


if __name__ == "__main__":
    main()
