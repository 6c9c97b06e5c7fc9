"""Translation CPU time: Fast Downward's translator as it comes against the translator worker's grounding.

    python benchmarks/planning/translation_cpu.py --out benchmarks/planning/translation_cpu
    git show REV:hiprl/planning/backends/translator_worker.py > /tmp/worker_before.py
    python benchmarks/planning/translation_cpu.py --also /tmp/worker_before.py   # a third column

The example kitchens (hiprl.planning.examples.example_state, opening positions shared at about
0.7 a receptacle, as in AI2-THOR's kitchens; the counting goal for Mug and a VSP task for an apple
on a table top), three seeds a size, are each translated by the translator as it comes and
with translator_worker.py's patched grounding, in one warm process (imports done, a first
round untimed), the columns in turn for each task. The figure is the process's CPU time
(`time.process_time`), best of `--repeats` rounds: less moved by other load than wall time,
but still moved by it (these machines are shared: their speed drifts over seconds), so run it
on an idle machine and read the ratios. The last column is the worker given the domain cut
down to what the task's goal can need (`hiprl.planning.relevance`, as the planner now does;
the analysis, uncached, timed with it). Every task's SAS file must be the same in every
column, byte for byte: the script stops otherwise.
"""

from __future__ import annotations

import argparse
import gc
import hashlib
import importlib.util
import json
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from statistics import median

SIZES = [(10, 7), (20, 14), (40, 28), (80, 56)]  # (receptacles, opening positions)
SEEDS = (0, 1, 2)
GOALS = ("iqa_counting", "vsp")
WORKER = Path(__file__).resolve().parents[2] / "hiprl" / "planning" / "backends" / "translator_worker.py"
RELEVANT = "worker, relevant domain"


def problems(folder: Path) -> list[dict]:
    from hiprl.planning import DOMAIN_PATH, ObjectState, write_problem
    from hiprl.planning.examples import example_state
    from hiprl.planning.pddl import normalise_domain, normalise_problem

    domain = folder / "domain.pddl"
    domain.write_text(normalise_domain(DOMAIN_PATH.read_text()))
    cases = []
    for receptacles, positions in SIZES:
        for seed in SEEDS:
            state = example_state(receptacles, seed=seed, positions=positions)
            for goal in GOALS:
                if goal == "vsp":
                    table = next(r for r in state.receptacles if r.receptacle_class == "TableTop")
                    task = replace(state, objects=(*state.objects, ObjectState("Apple|1", "Apple", receptacle=table.id)))
                    text = write_problem(task, goal, object_type="Apple", receptacle_type="Fridge")
                else:
                    text = write_problem(state, goal, object_type="Mug")
                path = folder / f"{receptacles}-{seed}-{goal}.pddl"
                path.write_text(normalise_problem(text))
                cases.append({"receptacles": receptacles, "positions": positions, "seed": seed, "goal": goal,
                              "domain": str(domain), "problem": str(path)})
    return cases


def groundings(workers: dict[str, Path | None]) -> dict[str, object]:
    """Per column, the `Effect.instantiate` to translate with: the translator's own (None), or the
    one a translator_worker.py file patches in (each patch made over the translator's own)."""
    from fast_downward.translate.pddl import effects

    own = effects.Effect.instantiate
    chosen = {}
    for label, worker in workers.items():
        if worker is not None:  # loaded by path: an earlier revision's file may share the module's name
            spec = importlib.util.spec_from_file_location(f"grounding_{len(chosen)}", worker)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            module._ground_quantified_effects()
        chosen[label] = effects.Effect.instantiate
        effects.Effect.instantiate = own
    return chosen


def run(workers: dict[str, Path | None], cases: list[dict], repeats: int) -> dict[str, list[dict]]:
    """Translate every case with every column's grounding, in turn (A B C A B C ...: the machine's
    speed drifts, and so each column meets the same drift); per column and case the best CPU ms
    and the SAS file's digest."""
    sys.path.insert(0, str(WORKER.parent))
    import translator_worker

    sys.path.pop(0)
    import fast_downward.translate.main  # noqa: F401  (imports before timing)
    from fast_downward.translate.pddl import effects

    from hiprl.planning.relevance import _relevant_domain, relevant_domain

    chosen = groundings(workers)
    columns = {**{label: (instantiate, False) for label, instantiate in chosen.items()},
               RELEVANT: (chosen["worker"], True)}
    own = effects.Effect.instantiate
    gc.freeze()
    best = {label: [float("inf")] * len(cases) for label in columns}
    digests: dict[str, list[str]] = {label: [""] * len(cases) for label in columns}
    operators = [0] * len(cases)
    for attempt in range(repeats + 1):
        for index, case in enumerate(cases):
            for label, (instantiate, prune) in columns.items():
                sas = Path(case["problem"]).with_suffix(f".{index}.sas")
                request = {"domain": case["domain"], "problem": case["problem"], "sas": str(sas), "options": []}
                effects.Effect.instantiate = instantiate
                gc.disable()
                started = time.process_time()
                if prune:
                    _relevant_domain.cache_clear()
                    pruned = Path(case["problem"]).with_suffix(".relevant-domain.pddl")
                    pruned.write_text(relevant_domain(Path(case["domain"]).read_text(),
                                                      Path(case["problem"]).read_text()).text)
                    request["domain"] = str(pruned)
                reply = translator_worker.translate(request)
                spent = time.process_time() - started
                gc.enable()
                effects.Effect.instantiate = own
                gc.collect()
                if reply["code"] != 0:
                    raise SystemExit(f"{case['problem']}: translator exit {reply['code']}: {reply['output']}")
                if attempt:  # the first round is untimed
                    best[label][index] = min(best[label][index], spent)
                text = sas.read_text()
                digests[label][index] = hashlib.sha256(text.encode()).hexdigest()
                operators[index] = text.count("begin_operator")
    return {label: [{**case, "cpu_ms": best[label][i] * 1000, "sha256": digests[label][i], "operators": operators[i]}
                    for i, case in enumerate(cases)] for label in columns}


def markdown(rows: dict[str, list[dict]], command: str) -> str:
    arms = list(rows)
    goals = [goal for goal in GOALS if any(r["goal"] == goal for r in rows[arms[0]])]
    lines = [
        "# Translation CPU: Fast Downward's translator as it comes against the worker's grounding",
        "",
        (f"`{command}` (CPU ms, median over {len(SEEDS)} seeds a size and goal, each the best of "
         "its repeats; every SAS file byte-identical across the columns)"),
        "",
        "| receptacles / positions | goal | operators (median) | " + " | ".join(arms) + f" | as it comes / {arms[-1]} |",
        "|---|---|---|" + "---|" * len(arms) + "---|",
    ]
    for receptacles, positions in SIZES:
        for goal in goals:
            chosen = {arm: [r for r in rows[arm] if r["receptacles"] == receptacles and r["goal"] == goal]
                      for arm in arms}
            medians = [median(r["cpu_ms"] for r in chosen[arm]) for arm in arms]
            operators = median(r["operators"] for r in chosen[arms[0]])
            lines.append(f"| {receptacles} / {positions} | {goal} | {operators:.0f} | "
                         + " | ".join(f"{m:.0f}" for m in medians) + f" | {medians[0] / medians[-1]:.2f} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--goal", choices=GOALS, action="append", default=None,
                        help="only these goals (default: every one)")
    parser.add_argument("--also", type=Path, action="append", default=[],
                        help="another translator_worker.py (e.g. an earlier revision's) for a column between")
    parser.add_argument("--out", type=Path, default=None, help="path prefix for the .md and .json")
    args = parser.parse_args()
    workers = {"as it comes": None, **{p.stem: p.resolve() for p in args.also}, "worker": WORKER}
    with tempfile.TemporaryDirectory(prefix="hiprl-translation-") as work:
        cases = [case for case in problems(Path(work)) if case["goal"] in (args.goal or GOALS)]
        rows = run(workers, cases, args.repeats)
    for label, arm_rows in rows.items():
        for plain, other in zip(rows["as it comes"], arm_rows):
            if plain["sha256"] != other["sha256"]:
                raise SystemExit(f"{plain['problem']}: {label}'s SAS file differs from the translator's")
    command = " ".join(["python benchmarks/planning/translation_cpu.py", f"--repeats {args.repeats}",
                        *(f"--goal {goal}" for goal in args.goal or ()),
                        *(f"--also {p}" for p in args.also)])
    text = markdown(rows, command)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
