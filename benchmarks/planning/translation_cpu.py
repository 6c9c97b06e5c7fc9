"""Translation CPU time: Fast Downward's translator as it comes against the translator worker's grounding.

    python benchmarks/planning/translation_cpu.py --out benchmarks/planning/translation_cpu
    git show REV:hiprl/planning/backends/translator_worker.py > /tmp/worker_before.py
    python benchmarks/planning/translation_cpu.py --also /tmp/worker_before.py   # a third column

The example kitchens (hiprl.planning.examples.example_state, opening positions shared at about
0.7 a receptacle, as in AI2-THOR's kitchens; the counting goal for Mug and a VSP task for an apple
on a table top), three seeds a size, are each translated in one process by the translator as it
comes and in another by translator_worker.py's patched grounding. Both processes are warm
(imports done, each task translated once untimed); the figure is the process's CPU time
(`time.process_time`), best of `--repeats` translations: less moved by other load than wall
time, but still moved by it (shared caches), so run it on an idle machine. Every task's
SAS file must be the same in both, byte for byte: the script stops otherwise.
"""

from __future__ import annotations

import argparse
import gc
import hashlib
import importlib
import json
import subprocess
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


def run_arm(worker: Path, patched: bool, cases: list[dict], repeats: int) -> list[dict]:
    """In this process: translate each case with `worker`'s translate(), its grounding patched in or
    not; CPU ms and SAS digest."""
    sys.path.insert(0, str(worker.parent))
    translator_worker = importlib.import_module(worker.stem)
    sys.path.pop(0)
    import fast_downward.translate.main  # noqa: F401  (imports before timing)

    if patched:
        translator_worker._ground_quantified_effects()
    gc.freeze()
    rows = []
    for case in cases:
        sas = Path(case["problem"]).with_suffix(f".{worker.stem}.{int(patched)}.sas")
        request = {"domain": case["domain"], "problem": case["problem"], "sas": str(sas), "options": []}
        best = float("inf")
        for attempt in range(repeats + 1):
            gc.disable()
            started = time.process_time()
            reply = translator_worker.translate(request)
            spent = time.process_time() - started
            gc.enable()
            gc.collect()
            if reply["code"] != 0:
                raise SystemExit(f"{case['problem']}: translator exit {reply['code']}: {reply['output']}")
            if attempt:  # the first is untimed
                best = min(best, spent)
        digest = hashlib.sha256(sas.read_bytes()).hexdigest()
        rows.append({**case, "cpu_ms": best * 1000, "sha256": digest, "operators": sas.read_text().count("begin_operator")})
    return rows


def markdown(rows: dict[str, list[dict]], command: str) -> str:
    arms = list(rows)
    lines = [
        "# Translation CPU: Fast Downward's translator as it comes against the worker's grounding",
        "",
        (f"`{command}` (CPU ms, median over {len(SEEDS)} seeds x {len(GOALS)} goals a size, each the best of "
         "its repeats; every SAS file byte-identical across the columns)"),
        "",
        "| receptacles / positions | operators (median) | " + " | ".join(arms) + " | as it comes / worker |",
        "|---|---|" + "---|" * len(arms) + "---|",
    ]
    for receptacles, positions in SIZES:
        medians = [median(r["cpu_ms"] for r in rows[arm] if r["receptacles"] == receptacles) for arm in arms]
        operators = median(r["operators"] for r in rows[arms[0]] if r["receptacles"] == receptacles)
        lines.append(f"| {receptacles} / {positions} | {operators:.0f} | " + " | ".join(f"{m:.0f}" for m in medians)
                     + f" | {medians[0] / medians[-1]:.2f} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--also", type=Path, action="append", default=[],
                        help="another translator_worker.py (e.g. an earlier revision's) for a column between")
    parser.add_argument("--out", type=Path, default=None, help="path prefix for the .md and .json")
    parser.add_argument("--arm", type=Path, help=argparse.SUPPRESS)  # a child's one worker file
    parser.add_argument("--patched", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--cases", type=Path, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.arm:
        print(json.dumps(run_arm(args.arm, args.patched, json.loads(args.cases.read_text()), args.repeats)))
        return
    arms = {"as it comes": (WORKER, False), **{p.stem: (p.resolve(), True) for p in args.also},
            "worker": (WORKER, True)}
    with tempfile.TemporaryDirectory(prefix="hiprl-translation-") as work:
        folder = Path(work)
        cases_file = folder / "cases.json"
        cases_file.write_text(json.dumps(problems(folder)))
        rows = {}
        for label, (worker, patched) in arms.items():  # one process each: the grounding is a global patch
            child = subprocess.run([sys.executable, __file__, "--arm", str(worker), *(["--patched"] if patched else []),
                                    "--cases", str(cases_file), "--repeats", str(args.repeats)],
                                   check=True, capture_output=True, text=True)
            rows[label] = json.loads(child.stdout.splitlines()[-1])
    for label, arm_rows in rows.items():
        for plain, other in zip(rows["as it comes"], arm_rows):
            if plain["sha256"] != other["sha256"]:
                raise SystemExit(f"{plain['problem']}: {label}'s SAS file differs from the translator's")
    command = " ".join(["python benchmarks/planning/translation_cpu.py", f"--repeats {args.repeats}",
                        *(f"--also {p}" for p in args.also)])
    text = markdown(rows, command)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
