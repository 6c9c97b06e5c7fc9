"""Cold and repeated calls of the default planner on the example kitchens: time and route cost.

    python benchmarks/planning/cold_calls.py

Each kitchen (hiprl.planning.examples.example_state, counting goal for Mug) is solved by one
planner kept between kitchens (its translator worker warm, its caches holding other kitchens):
"cold" is the first call on the kitchen (translation, search, route improvement), "again" the
same problem asked again (the kept plan).
"""

from __future__ import annotations

from hiprl.planning import DOMAIN_PATH, FastDownwardPlanner, build_problem, load_domain
from hiprl.planning.examples import example_state

SIZES = [(10, 10), (20, 14), (40, 28), (40, 40), (80, 56), (80, 80)]  # (receptacles, opening positions)


def main() -> None:
    domain = load_domain(DOMAIN_PATH)
    planner = FastDownwardPlanner()
    print("| receptacles | positions | seed | cost | cold ms | again ms |")
    print("|---|---|---|---|---|---|")
    for receptacles, positions in SIZES:
        for seed in range(2):
            state = example_state(receptacles, seed=seed, positions=positions)
            problem = build_problem(state, "iqa_counting", object_type="Mug").text
            cold, again = planner.solve(domain, problem), planner.solve(domain, problem)
            print(f"| {receptacles} | {positions} | {seed} | {cold.cost:g} | {cold.seconds * 1000:.0f} | "
                  f"{again.seconds * 1000:.0f} |", flush=True)
    planner.close()


if __name__ == "__main__":
    main()
