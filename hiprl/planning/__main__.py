"""`python -m hiprl.planning DOMAIN PROBLEM [--planner NAME] [--timeout S]`.

Prints the plan, one PDDL action a line, then `; status: STATUS` and
`; cost: COST`. STATUS is one of solved, unsolvable, timeout, error; a goal
that already holds is `solved` with an empty plan and cost 0. Exits 0 only
when solved; on error the planner's message goes to stderr, on one line.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hiprl.planning import DEFAULT_TIMEOUT, PLANNERS, PlanStatus, get_planner
from hiprl.planning.pddl import load_domain, load_problem
from hiprl.planning.sexpr import PddlError


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m hiprl.planning", description=__doc__.splitlines()[0])
    parser.add_argument("domain", help="PDDL domain file (Metric-FF dialect accepted)")
    parser.add_argument("problem", help="PDDL problem file")
    parser.add_argument("--planner", default="fast_downward", choices=sorted(PLANNERS))
    parser.add_argument(
        "--timeout", type=float, default=DEFAULT_TIMEOUT, help="seconds (default %(default)s)"
    )
    args = parser.parse_args(argv)
    if args.timeout <= 0:
        parser.error(f"--timeout must be positive, got {args.timeout:g}")
    try:  # read here, so that errors name the files
        domain, problem = load_domain(Path(args.domain)), load_problem(Path(args.problem))
    except PddlError as error:
        print(error, file=sys.stderr)
        print("; status: error")
        return 1
    planner = get_planner(args.planner, timeout=args.timeout)
    try:
        result = planner.solve(domain, problem)
    finally:
        planner.close()
    for action in result.actions:
        print(action)
    status = PlanStatus.SOLVED if result.status is PlanStatus.GOAL_ALREADY_TRUE else result.status
    print(f"; status: {status}")
    print(f"; cost: {_cost(result)}")
    if result.message and not result.solved:
        print(result.message.replace("\n", " "), file=sys.stderr)
    return 0 if result.solved else 1


def _cost(result) -> str:
    if result.cost is None:
        return "0" if result.status is PlanStatus.GOAL_ALREADY_TRUE else "none"
    return f"{result.cost:g}"


if __name__ == "__main__":
    sys.exit(main())
