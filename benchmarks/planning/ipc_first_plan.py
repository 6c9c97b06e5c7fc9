"""First plans on IPC domains: hiprl's default planner against Fast Downward's own lama-first.

    python benchmarks/planning/ipc_first_plan.py --out benchmarks/planning/ipc_first_plan.json

Five well-known IPC domains (`ipc/*.pddl`: Blocksworld, Gripper, Logistics,
Miconic, Visitall), each with seeded problems of growing size written here.
Each problem is solved by

- `hiprl default`: `FastDownwardPlanner()` as `conf/planner/fast_downward.yaml` builds it
  (lama-first to its first plan, then the route improver), one planner kept for the
  whole run, as `hiprl.planning.solve()` keeps its backends warm;
- `fd lama-first`: Fast Downward's own driver, `fast-downward.py --alias lama-first`,
  a fresh process per problem (translator and search), as a user runs it;
- `lazy greedy FF`: the old default's first iteration (lazy greedy search with FF
  alone), not improved.

Reported: wall seconds to the plan, its length and cost (unit costs here), or the
failure within the timeout. One core, idle machine.
"""

from __future__ import annotations

import argparse
import itertools
import json
import platform
import random
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from hiprl.planning import FastDownwardPlanner
from hiprl.planning.backends.base import package_dir
from hiprl.planning.backends.fast_downward import GREEDY_SEARCH

IPC_DIR = Path(__file__).resolve().parent / "ipc"


def blocksworld(blocks: int, seed: int) -> str:
    rng = random.Random(seed)

    def towers() -> list[list[str]]:
        names = [f"b{i}" for i in range(blocks)]
        rng.shuffle(names)
        stacks: list[list[str]] = []
        for name in names:
            if stacks and rng.random() < 0.7:
                rng.choice(stacks).append(name)
            else:
                stacks.append([name])
        return stacks

    def facts(stacks: list[list[str]], goal: bool) -> str:
        out = []
        for stack in stacks:
            out.append(f"(on-table {stack[0]})")
            out += [f"(on {upper} {lower})" for lower, upper in itertools.pairwise(stack)]
            if not goal:
                out.append(f"(clear {stack[-1]})")
        return " ".join(out)

    objects = " ".join(f"b{i}" for i in range(blocks))
    return (f"(define (problem bw-{blocks}-{seed}) (:domain blocksworld) (:objects {objects})"
            f" (:init (arm-empty) {facts(towers(), False)}) (:goal (and {facts(towers(), True)})))")


def gripper(balls: int, seed: int) -> str:
    names = " ".join(f"ball{i}" for i in range(balls))
    init = " ".join(f"(ball ball{i}) (at ball{i} rooma)" for i in range(balls))
    goal = " ".join(f"(at ball{i} roomb)" for i in range(balls))
    return (f"(define (problem gripper-{balls}) (:domain gripper) (:objects rooma roomb left right {names})"
            " (:init (room rooma) (room roomb) (gripper left) (gripper right) (free left) (free right)"
            f" (at-robby rooma) {init}) (:goal (and {goal})))")


def logistics(packages: int, seed: int) -> str:
    rng = random.Random(seed)
    cities, per_city, planes = max(2, packages // 3), 3, max(1, packages // 6)
    places = {c: [f"apt{c}"] + [f"pos{c}-{k}" for k in range(per_city - 1)] for c in range(cities)}
    every = [p for ps in places.values() for p in ps]
    objects = (" ".join(f"city{c}" for c in places) + " - city "
               + " ".join(f"apt{c}" for c in places) + " - airport "
               + " ".join(p for p in every if p.startswith("pos")) + " - location "
               + " ".join(f"truck{c}" for c in places) + " - truck "
               + " ".join(f"plane{a}" for a in range(planes)) + " - airplane "
               + " ".join(f"pkg{i}" for i in range(packages)) + " - package")
    init = [f"(in-city {p} city{c})" for c, ps in places.items() for p in ps]
    init += [f"(at truck{c} {rng.choice(ps)})" for c, ps in places.items()]
    init += [f"(at plane{a} apt{rng.randrange(cities)})" for a in range(planes)]
    init += [f"(at pkg{i} {rng.choice(every)})" for i in range(packages)]
    goal = [f"(at pkg{i} {rng.choice(every)})" for i in range(packages)]
    return (f"(define (problem logistics-{packages}-{seed}) (:domain logistics) (:objects {objects})"
            f" (:init {' '.join(init)}) (:goal (and {' '.join(goal)})))")


def miconic(passengers: int, seed: int) -> str:
    rng = random.Random(seed)
    floors = max(4, passengers)
    objects = (" ".join(f"p{i}" for i in range(passengers)) + " - passenger "
               + " ".join(f"f{k}" for k in range(floors)) + " - floor")
    init = [f"(above f{a} f{b})" for a in range(floors) for b in range(a + 1, floors)]
    for i in range(passengers):
        origin, destination = rng.sample(range(floors), 2)
        init += [f"(origin p{i} f{origin})", f"(destin p{i} f{destination})"]
    init.append(f"(lift-at f{rng.randrange(floors)})")
    goal = " ".join(f"(served p{i})" for i in range(passengers))
    return (f"(define (problem miconic-{passengers}-{seed}) (:domain miconic) (:objects {objects})"
            f" (:init {' '.join(init)}) (:goal (and {goal})))")


def visitall(side: int, seed: int) -> str:
    cells = [f"c{x}-{y}" for x in range(side) for y in range(side)]
    init = ["(at-robot c0-0)", "(visited c0-0)"]
    for x in range(side):
        for y in range(side):
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                if 0 <= x + dx < side and 0 <= y + dy < side:
                    init.append(f"(connected c{x}-{y} c{x + dx}-{y + dy})")
    goal = " ".join(f"(visited {cell})" for cell in cells)
    return (f"(define (problem visitall-{side}) (:domain grid-visit-all) (:objects {' '.join(cells)} - place)"
            f" (:init {' '.join(init)}) (:goal (and {goal})))")


#: domain file -> (problem writer, sizes)
DOMAINS: dict[str, tuple[Callable[[int, int], str], tuple[int, ...]]] = {
    "blocksworld": (blocksworld, (10, 20, 30)),
    "gripper": (gripper, (10, 30, 60)),
    "logistics": (logistics, (6, 12, 24)),
    "miconic": (miconic, (10, 20, 40)),
    "visitall": (visitall, (6, 10, 14)),
}


def run_planner(planner: FastDownwardPlanner, domain: str, problem: str, timeout: float) -> dict:
    result = planner.solve(domain, problem, timeout=timeout)
    return {"seconds": round(result.seconds, 3), "status": result.status.value,
            "length": len(result.actions) if result.solved else None,
            "cost": result.cost if result.solved else None}


def run_lama_first(domain: str, problem: str, timeout: float) -> dict:
    driver = package_dir("up_fast_downward") / "downward" / "fast-downward.py"
    with tempfile.TemporaryDirectory(prefix="hiprl-ipc-") as work:
        work_dir = Path(work)
        (work_dir / "domain.pddl").write_text(domain)
        (work_dir / "problem.pddl").write_text(problem)
        started = time.perf_counter()
        try:
            done = subprocess.run([sys.executable, str(driver), "--alias", "lama-first", "domain.pddl",
                                   "problem.pddl"], cwd=work_dir, capture_output=True, text=True, timeout=timeout,
                                  check=False)
        except subprocess.TimeoutExpired:
            return {"seconds": round(time.perf_counter() - started, 3), "status": "timeout", "length": None,
                    "cost": None}
        seconds = time.perf_counter() - started
        plan = work_dir / "sas_plan"
        if done.returncode != 0 or not plan.exists():
            return {"seconds": round(seconds, 3), "status": f"exit {done.returncode}", "length": None,
                    "cost": None}
        actions = [line for line in plan.read_text().splitlines() if line.startswith("(")]
        return {"seconds": round(seconds, 3), "status": "solved", "length": len(actions), "cost": len(actions)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--out", default="benchmarks/planning/ipc_first_plan.json")
    args = parser.parse_args()
    default = FastDownwardPlanner()
    greedy = FastDownwardPlanner(search=GREEDY_SEARCH, improve_checks=0)
    default.solve((IPC_DIR / "gripper.pddl").read_text(), gripper(2, 0))  # start the translator worker
    greedy.solve((IPC_DIR / "gripper.pddl").read_text(), gripper(2, 0))
    rows = []
    for name, (write, sizes) in DOMAINS.items():
        domain = (IPC_DIR / f"{name}.pddl").read_text()
        for size in sizes:
            problem = write(size, 0)
            row = {"domain": name, "size": size,
                   "hiprl default": run_planner(default, domain, problem, args.timeout),
                   "fd lama-first": run_lama_first(domain, problem, args.timeout),
                   "lazy greedy FF": run_planner(greedy, domain, problem, args.timeout)}
            rows.append(row)
            print(json.dumps(row), flush=True)
    default.close()
    greedy.close()
    results = {"command": f"python benchmarks/planning/ipc_first_plan.py --timeout {args.timeout:g}",
               "machine": f"{platform.machine()}, Python {platform.python_version()}", "rows": rows}
    Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    write_markdown(results, Path(args.out).with_suffix(".md"))


def write_markdown(results: dict, path: Path) -> None:
    configs = ("hiprl default", "fd lama-first", "lazy greedy FF")
    lines = ["# First plans on IPC domains", "", f"`{results['command']}`, {results['machine']}, idle machine.",
             "Seconds to the plan (plan length); a failure is named.", "",
             "| domain | size | " + " | ".join(configs) + " |", "|---|---|" + "---|" * len(configs)]

    def cell(entry: dict) -> str:
        return f"{entry['seconds']:.2f} ({entry['length']})" if entry["length"] is not None else \
            f"{entry['status']} after {entry['seconds']:.1f} s"

    for row in results["rows"]:
        lines.append(f"| {row['domain']} | {row['size']} | " + " | ".join(cell(row[c]) for c in configs) + " |")
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
