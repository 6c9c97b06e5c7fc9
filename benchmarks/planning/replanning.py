"""Replanning latency and plan cost, the way the Planner controller uses a planner.

For each kitchen size and seed: one cold call on the first state, then the
plan's first step is executed (hiprl.planning.examples.execute: a perfect
executor and detector) and the next state is solved again, for `--steps`
steps ("on_plan" replans). After each step a second planner instance, warmed
on the same state, also solves a state where the agent went somewhere else
instead ("off_plan": the state changed, but not as the plan predicted).

Cost: the cost already executed plus the cost of the plan returned (the total
route the controller is committed to), relative to the best such total any
configuration reached for that kitchen.

    python benchmarks/planning/replanning.py            # writes results.json and results.md here
    python benchmarks/planning/replanning.py --sizes 10 20 --seeds 1 --steps 4 --configs fd_default
"""

from __future__ import annotations

import argparse
import json
import platform
import random
import statistics
import time
from pathlib import Path

from hiprl.planning import GotoLocation, PlanStatus, build_problem, get_planner, load_domain
from hiprl.planning.backends.fast_downward import DEFAULT_SEARCH, GREEDY_SEARCH
from hiprl.planning.examples import example_state, execute

HERE = Path(__file__).resolve().parent
GOAL = ("iqa_counting", {"object_type": "Mug"})  # the hardest goal: every capable receptacle checked
#: name -> (backend, options, replans: False runs the cold call only)
CONFIGS: dict[str, tuple[str, dict, bool]] = {
    # The starting point: a fresh translator process and one lazy greedy search at every call.
    "fd_greedy_fresh": (
        "fast_downward",
        dict(search=GREEDY_SEARCH, improve_checks=0, translator="process", reuse_translation=False, reuse_plan=False),
        True,
    ),
    "fd_greedy_cached": ("fast_downward", dict(search=GREEDY_SEARCH, improve_checks=0, reuse_plan=False), True),
    # The default search without the route improver, and the default itself.
    "fd_lama_first": ("fast_downward", dict(search=DEFAULT_SEARCH, improve_checks=0), True),
    "fd_default": ("fast_downward", {}, True),  # conf/planner/fast_downward.yaml's values
    "enhsp_hadd_gbfs": ("enhsp", dict(options="-h hadd -s gbfs"), True),
}
ENHSP_MAX_RECEPTACLES = 20  # ENHSP needs tens of seconds a call beyond this


def default_options() -> dict:
    from omegaconf import OmegaConf

    node = OmegaConf.to_container(OmegaConf.load(HERE.parents[1] / "conf" / "planner" / "fast_downward.yaml"))
    node.pop("_target_")
    return node


def run_kitchen(config: str, receptacles: int, seed: int, steps: int, domain: str, timeout: float) -> dict:
    backend, options, replans = CONFIGS[config]
    options = (default_options() if config == "fd_default" else options) | {"timeout": timeout}
    steps = steps if replans else 0
    planner, probe = get_planner(backend, **options), get_planner(backend, **options)
    rng = random.Random(seed)
    state = example_state(receptacles, seed=seed)
    calls, executed = [], 0.0
    for step in range(steps + 1):
        problem = build_problem(state, GOAL[0], **GOAL[1])
        result = planner.solve(domain, problem.text)
        calls.append(
            dict(
                kind="cold" if step == 0 else "on_plan",
                ms=result.seconds * 1000,
                status=str(result.status),
                total=None if result.cost is None else executed + result.cost,
                reused="previous plan" in result.message,
            )
        )
        if result.status is not PlanStatus.SOLVED or not result.plan:
            break
        if step > 0:  # off-plan: the agent walked to another receptacle instead of the plan's first step
            if step == 1:  # the problem's static part stays the same from here on: warm the probe once
                probe.solve(domain, problem.text)
            others = sorted({r.location for r in state.receptacles} - {state.agent_location})
            detour = execute(state, GotoLocation("agent0", state.agent_location, rng.choice(others)))
            off = probe.solve(domain, build_problem(detour, GOAL[0], **GOAL[1]).text)
            calls.append(
                dict(kind="off_plan", ms=off.seconds * 1000, status=str(off.status), total=None, reused=False)
            )
        first = problem.resolve(result.plan[0])
        executed += state.distance(first.start, first.end) if isinstance(first, GotoLocation) else 1
        state = execute(state, first)
    planner.close()
    probe.close()
    return dict(config=config, receptacles=receptacles, seed=seed, calls=calls)


def summarise(runs: list[dict]) -> list[dict]:
    best = {}
    for run in runs:
        totals = [c["total"] for c in run["calls"] if c["total"] is not None]
        key = (run["receptacles"], run["seed"])
        if totals:
            best[key] = min(best.get(key, float("inf")), *totals)
    rows = []
    for config in CONFIGS:
        for size in sorted({r["receptacles"] for r in runs}):
            group = [r for r in runs if r["config"] == config and r["receptacles"] == size]
            if not group:
                continue
            row = dict(config=config, receptacles=size)
            for kind in ("cold", "on_plan", "off_plan"):
                ms = [c["ms"] for r in group for c in r["calls"] if c["kind"] == kind]
                if ms:
                    row[f"{kind}_median_ms"] = statistics.median(ms)
                    row[f"{kind}_p95_ms"] = _percentile(ms, 95)
            ratios = [
                c["total"] / best[(r["receptacles"], r["seed"])]
                for r in group
                for c in r["calls"]
                if c["total"] is not None and c["kind"] != "off_plan"
            ]
            cold = [
                c["total"] / best[(r["receptacles"], r["seed"])]
                for r in group
                for c in r["calls"]
                if c["kind"] == "cold" and c["total"] is not None
            ]
            row["cost_ratio_median"] = statistics.median(ratios) if ratios else None
            row["cost_ratio_max"] = max(ratios) if ratios else None
            row["cold_cost_ratio_median"] = statistics.median(cold) if cold else None
            reused = [c["reused"] for r in group for c in r["calls"] if c["kind"] == "on_plan"]
            row["plan_reuse_rate"] = sum(reused) / len(reused) if reused else None
            row["statuses"] = sorted({c["status"] for r in group for c in r["calls"]})
            rows.append(row)
    return rows


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q / 100 * (len(ordered) - 1)))]


def markdown(rows: list[dict], meta: dict) -> str:
    def fmt(value, digits=0):
        return "-" if value is None else f"{value:.{digits}f}"

    lines = [
        "# Replanning benchmark (planner backends)",
        "",
        f"Machine: {meta['machine']}; goal: {meta['goal']}; "
        f"{meta['seeds']} seeds x {meta['steps']} steps a size; "
        f"command: `{meta['command']}`.",
        "",
        "Latency in ms (median / p95). cold: first call on a kitchen; on_plan: replan after executing the "
        "plan's first step; off_plan: replan after the agent went elsewhere. Cost: executed + planned "
        "route relative to the best any configuration reached for the same kitchen (1.00 = best).",
        "",
        "| config | receptacles | cold | on_plan | off_plan | cost ratio median / max | cold cost ratio "
        "| plan reused |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in rows:
        lines.append(
            f"| {row['config']} | {row['receptacles']} "
            f"| {fmt(row.get('cold_median_ms'))} / {fmt(row.get('cold_p95_ms'))} "
            f"| {fmt(row.get('on_plan_median_ms'))} / {fmt(row.get('on_plan_p95_ms'))} "
            f"| {fmt(row.get('off_plan_median_ms'))} / {fmt(row.get('off_plan_p95_ms'))} "
            f"| {fmt(row['cost_ratio_median'], 2)} / {fmt(row['cost_ratio_max'], 2)} "
            f"| {fmt(row['cold_cost_ratio_median'], 2)} | {fmt(row['plan_reuse_rate'], 2)} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10, 20, 40, 80])
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--steps", type=int, default=8)
    parser.add_argument("--configs", nargs="+", default=list(CONFIGS), choices=list(CONFIGS))
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("--out", type=Path, default=HERE)
    args = parser.parse_args()
    domain = load_domain()
    runs = []
    for size in args.sizes:
        for config in args.configs:
            if CONFIGS[config][0] == "enhsp" and size > ENHSP_MAX_RECEPTACLES:
                continue
            for seed in range(args.seeds):
                started = time.perf_counter()
                runs.append(run_kitchen(config, size, seed, args.steps, domain, args.timeout))
                print(
                    f"{config:22s} {size:3d} receptacles seed {seed}: {time.perf_counter() - started:6.1f} s",
                    flush=True,
                )
    meta = dict(
        machine=f"{platform.processor() or platform.machine()}, {platform.python_version()}",
        goal=f"{GOAL[0]} {GOAL[1]}",
        seeds=args.seeds,
        steps=args.steps,
        command="python benchmarks/planning/replanning.py "
        + " ".join(
            f"--{k} {' '.join(map(str, v)) if isinstance(v, list) else v}"
            for k, v in vars(args).items()
            if k != "out"
        ),
        default_config=default_options(),
    )
    rows = summarise(runs)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "results.json").write_text(json.dumps(dict(meta=meta, summary=rows, runs=runs), indent=1))
    (args.out / "results.md").write_text(markdown(rows, meta))
    print(markdown(rows, meta))


if __name__ == "__main__":
    main()
